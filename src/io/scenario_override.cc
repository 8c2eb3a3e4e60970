#include "io/scenario_override.h"

#include <cmath>

#include <fmt/format.h>

#include "io/scenario_file.h"
#include "io/scenario_toml.h"

namespace hydroservo {
namespace {

std::pair<std::string, std::string> Split(const std::string& key) {
  const auto dot = key.rfind('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 == key.size())
    throw ScenarioError(fmt::format(
        "--vary {}: give the table and the key, as plant.mass_kg or controller.kp_v_per_m", key));
  return {key.substr(0, dot), key.substr(dot + 1)};
}

}  // namespace

toml::table OverrideTable(const toml::table& base,
                          const std::vector<std::pair<std::string, double>>& values) {
  toml::table doc = base;
  for (const auto& [key, value] : values) {
    const auto [table, name] = Split(key);
    toml::table* t = doc[table].as_table();
    if (t == nullptr) {
      doc.insert(table, toml::table{});
      t = doc[table].as_table();
    }
    // A whole value stays an integer where the file wrote one (delay_samples = 1 reads back as
    // written); a fraction goes in as it is, and the reader decides: a whole-number key refuses
    // it, a real one written without a decimal point (mass_kg = 5) takes it.
    const toml::node* old = t->get(name);
    if (old && old->is_integer() && value == std::floor(value) && std::abs(value) < 9e15) {
      t->insert_or_assign(name, static_cast<std::int64_t>(value));
    } else {
      t->insert_or_assign(name, value);
    }
  }
  return doc;
}

Scenario OverrideScenario(const toml::table& base, const std::string& file,
                          const std::vector<std::pair<std::string, double>>& values) {
  // The table itself, not its text read again, which saves a sweep's run the printing and
  // parsing. A copied TOML node loses its place in the file (toml++ copies no source), so the
  // unchanged file is read as it is, with its lines; a changed copy's messages name the key.
  if (values.empty()) return ScenarioFromTable(base, file);
  return ScenarioFromTable(OverrideTable(base, values), file);
}

double NominalValue(const toml::table& base, const std::string& file, const std::string& key) {
  const auto [table, name] = Split(key);
  if (const toml::table* t = base[table].as_table()) {
    if (const auto v = (*t)[name].value<double>()) return *v;
  }
  // A key the file leaves out has the value the run uses: its default (the parameter set's, the
  // controller kind's, ...), which the writer spells out with every key the run reads.
  try {
    const toml::table written = ParseToml(ScenarioToToml(OverrideScenario(base, file, {})), file);
    if (const toml::table* t = written[table].as_table()) {
      if (const auto v = (*t)[name].value<double>()) return *v;
    }
  } catch (const std::invalid_argument&) {
    // A scenario a file cannot say (a chirp reference): its keys must be in the file.
  }
  // A misspelt key is said as the reader says it; a trial value's other rules do not matter here.
  try {
    OverrideScenario(base, file, {{key, 0.0}});
  } catch (const UnknownKeyError&) {
    throw;
  } catch (const ScenarioError&) {
  }
  throw ScenarioError(fmt::format(
      "{}: {} has no value to spread around: this scenario does not read it (a sensor under a "
      "continuous controller, a key of another kind), or its value lives in a form a file "
      "cannot say",
      file, key));
}

}  // namespace hydroservo
