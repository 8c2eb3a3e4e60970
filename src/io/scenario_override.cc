#include "io/scenario_override.h"

#include <cmath>

#include <fmt/format.h>

#include "io/scenario_file.h"
#include "model/parameters.h"
#include "model/two_chamber_parameters.h"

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

toml::table OverrideTable(const toml::table& base, const std::string& file,
                          const std::vector<std::pair<std::string, double>>& values) {
  toml::table doc = base;
  for (const auto& [key, value] : values) {
    const auto [table, name] = Split(key);
    toml::table* t = doc[table].as_table();
    if (t == nullptr) {
      doc.insert(table, toml::table{});
      t = doc[table].as_table();
    }
    // Integers stay integers (delay_samples, adc_bits): the value must then be whole.
    if (const toml::node* old = t->get(name); old && old->is_integer()) {
      if (value != std::floor(value) || std::abs(value) > 9e15)
        throw WholeNumberError(
            fmt::format("{}: {} = {:g} must be a whole number", file, key, value));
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
  return ScenarioFromTable(OverrideTable(base, file, values), file);
}

double NominalValue(const toml::table& base, const std::string& file, const std::string& key) {
  const auto [table, name] = Split(key);
  if (const toml::table* t = base[table].as_table()) {
    if (const auto v = (*t)[name].value<double>()) return *v;
  }
  // A plant key's default is its kind's: the parameter set's, or the two-chamber plant's.
  if (table == "plant") {
    const Scenario s = OverrideScenario(base, file, {});
    if (const PlantParameters* paper = s.paper_plant()) {
      if (const ParameterInfo* info = FindParameter(name)) return paper->*info->member;
    } else if (const auto* two_chamber = std::get_if<TwoChamberOptions>(&s.plant)) {
      if (const TwoChamberParameterInfo* info = FindTwoChamberParameter(name))
        return two_chamber->parameters.*info->member;
    }
  }
  throw ScenarioError(
      fmt::format("{}: {} has no value to spread around: set it in the scenario file", file, key));
}

}  // namespace hydroservo
