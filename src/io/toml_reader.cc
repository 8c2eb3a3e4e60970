#include "io/toml_reader.h"

#include <cmath>
#include <optional>

#include <fmt/format.h>

#include "io/closest_name.h"
#include "io/echo.h"
#include "io/toml_nesting.h"

namespace hydroservo {

TomlTableReader::TomlTableReader(const toml::table& table, std::string file, std::string path)
    : table_(table), file_(std::move(file)), path_(std::move(path)) {}

std::string TomlTableReader::Location(const toml::source_region& region) const {
  // A node inserted in code (a swept value) has no place in a file: line 0.
  if (region.begin.line == 0) return file_;
  return fmt::format("{}:{}:{}", file_, region.begin.line, region.begin.column);
}

std::string TomlTableReader::Where(std::string_view key) const {
  const toml::node* node = table_.get(key);
  const std::string at = node ? Location(node->source()) : Location(table_.source());
  if (path_.empty()) return fmt::format("{}: {}", at, key);
  return fmt::format("{}: [{}] {}", at, path_, key);
}

std::string TomlTableReader::Message(std::string_view key, const std::string& message) const {
  // "[plant] mass_kg = nan must be ...": a message that goes on from the key ("= VALUE ...") or
  // that names the key itself ("mass_kg = ...") reads as one sentence, not "key: = ..." or
  // "key: key = ...".
  if (message.starts_with("= ")) return fmt::format("{} {}", Where(key), message);
  const std::string where = Where(key);
  if (message.starts_with(std::string(key) + " ") && where.ends_with(key))
    return where.substr(0, where.size() - key.size()) + message;
  return fmt::format("{}: {}", where, message);
}

void TomlTableReader::Fail(std::string_view key, const std::string& message) const {
  throw ScenarioError(Message(key, message));
}

bool TomlTableReader::Has(std::string_view key) const { return table_.contains(key); }

const toml::node* TomlTableReader::Node(std::string_view key) {
  known_.insert(std::string(key));
  return table_.get(key);
}

double TomlTableReader::Number(std::string_view key, double fallback) {
  const toml::node* node = Node(key);
  if (node == nullptr) return fallback;
  double value;
  if (const auto* i = node->as_integer()) {
    value = static_cast<double>(i->get());
  } else if (const auto* f = node->as_floating_point()) {
    value = f->get();
  } else {
    Fail(key, "must be a number");
  }
  if (!std::isfinite(value)) Fail(key, fmt::format("= {} must be a finite number", value));
  return value;
}

double TomlTableReader::Positive(std::string_view key, double fallback) {
  const double v = Number(key, fallback);
  if (!(v > 0.0)) Fail(key, fmt::format("= {:g} must be > 0", v));
  return v;
}

double TomlTableReader::NonNegative(std::string_view key, double fallback) {
  const double v = Number(key, fallback);
  if (!(v >= 0.0)) Fail(key, fmt::format("= {:g} must be >= 0", v));
  return v;
}

std::int64_t TomlTableReader::Integer(std::string_view key, std::int64_t fallback, std::int64_t min,
                                      std::int64_t max) {
  const toml::node* node = Node(key);
  if (node == nullptr) return fallback;
  // A float with a whole value (2.0, or what a sweep writes) counts as that whole number.
  std::optional<std::int64_t> value;
  if (const auto* i = node->as_integer()) value = i->get();
  if (const auto* f = node->as_floating_point();
      f && f->get() == std::floor(f->get()) && std::abs(f->get()) < 9e15)
    value = static_cast<std::int64_t>(f->get());
  if (!value)
    throw WholeNumberError(
        Message(key, fmt::format("must be a whole number in [{}, {}]", min, max)));
  if (*value < min || *value > max)
    Fail(key, fmt::format("= {} must be in [{}, {}]", *value, min, max));
  return *value;
}

std::vector<double> TomlTableReader::Numbers(std::string_view key,
                                             const std::vector<double>& fallback) {
  const toml::node* node = Node(key);
  if (node == nullptr) return fallback;
  const auto* array = node->as_array();
  if (array == nullptr) Fail(key, "must be an array of numbers, as [0.0, 0.5, 1.0]");
  std::vector<double> values;
  for (std::size_t i = 0; i < array->size(); ++i) {
    const toml::node& item = *array->get(i);
    std::optional<double> v;
    if (const auto* n = item.as_integer()) v = static_cast<double>(n->get());
    if (const auto* f = item.as_floating_point()) v = f->get();
    if (!v || !std::isfinite(*v)) Fail(key, fmt::format("entry {} must be a finite number", i + 1));
    values.push_back(*v);
  }
  return values;
}

std::string TomlTableReader::String(std::string_view key, const std::string& fallback) {
  const toml::node* node = Node(key);
  if (node == nullptr) return fallback;
  const auto* s = node->as_string();
  if (s == nullptr) Fail(key, "must be a string");
  return s->get();
}

bool TomlTableReader::Boolean(std::string_view key, bool fallback) {
  const toml::node* node = Node(key);
  if (node == nullptr) return fallback;
  const auto* b = node->as_boolean();
  if (b == nullptr) Fail(key, "must be true or false");
  return b->get();
}

std::optional<TomlTableReader> TomlTableReader::Table(std::string_view key) {
  const toml::node* node = Node(key);
  if (node == nullptr) return std::nullopt;
  const auto* t = node->as_table();
  if (t == nullptr) Fail(key, "must be a table");
  return TomlTableReader(*t, file_,
                         path_.empty() ? std::string(key) : path_ + "." + std::string(key));
}

std::optional<std::vector<TomlTableReader>> TomlTableReader::Tables(std::string_view key) {
  const toml::node* node = Node(key);
  if (node == nullptr) return std::nullopt;
  if (node->is_table()) return std::vector<TomlTableReader>{*Table(key)};
  const auto* array = node->as_array();
  if (array == nullptr) Fail(key, "must be a table or an array of tables ([[...]])");
  if (array->empty()) Fail(key, "is an empty array: give at least one table, or remove the key");
  const std::string base = path_.empty() ? std::string(key) : path_ + "." + std::string(key);
  std::vector<TomlTableReader> tables;
  for (std::size_t i = 0; i < array->size(); ++i) {
    const auto* t = (*array)[i].as_table();
    if (t == nullptr) Fail(key, fmt::format("[{}] must be a table", i + 1));
    if (t->empty())
      throw ScenarioError(fmt::format("{}: [[{}]] number {} holds no key: give its kind and keys",
                                      Location(t->source()), base, i + 1));
    tables.emplace_back(*t, file_, fmt::format("{}[{}]", base, i + 1));
  }
  return tables;
}

void TomlTableReader::RejectUnknownKeys() const {
  for (auto&& [key, node] : table_) {
    if (known_.count(std::string(key.str())) != 0) continue;
    std::string allowed;
    for (const auto& k : known_) allowed += (allowed.empty() ? "" : ", ") + k;
    const std::optional<std::string> near =
        ClosestName(key.str(), std::vector<std::string>(known_.begin(), known_.end()));
    throw UnknownKeyError(fmt::format("{}: unknown key \"{}\" in [{}]; allowed here: {}{}",
                                      Location(key.source()), CutEcho(key.str()),
                                      path_.empty() ? "top level" : path_, allowed,
                                      near ? fmt::format(" (did you mean \"{}\"?)", *near) : ""));
  }
}

toml::table ParseToml(std::string_view text, const std::string& file) {
  CheckTomlNesting(text, file);
  try {
    return toml::parse(text, file);
  } catch (const toml::parse_error& e) {
    throw ScenarioError(fmt::format("{}:{}:{}: malformed TOML: {}", file, e.source().begin.line,
                                    e.source().begin.column, e.description()));
  }
}

}  // namespace hydroservo
