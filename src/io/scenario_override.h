#pragma once
// A scenario with some of its keys set to other values, by their dotted names ("plant.mass_kg",
// "controller.kp_v_per_m"), checked as the file itself would be.

#include <string>
#include <utility>
#include <vector>

#include <toml++/toml.h>

#include "simulation/simulator.h"

namespace hydroservo {

/// The scenario's TOML table with each (key, value) set, not yet checked as a scenario (the
/// reader refuses a fraction for a whole-number key).
/// @throws ScenarioError for a key without a table.
toml::table OverrideTable(const toml::table& base,
                          const std::vector<std::pair<std::string, double>>& values);

/// The scenario text (TOML) with each (key, value) set; "" is the built-in default.
/// @throws ScenarioError as ParseScenario does, naming the key.
Scenario OverrideScenario(const toml::table& base, const std::string& file,
                          const std::vector<std::pair<std::string, double>>& values);

/// The value a dotted key has in the scenario file, or the built-in default of a plant parameter.
/// @throws ScenarioError when neither gives one.
double NominalValue(const toml::table& base, const std::string& file, const std::string& key);

}  // namespace hydroservo
