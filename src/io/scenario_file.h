#pragma once
// Scenario files (TOML): plant, sensor, controller, reference, simulation and solver.

#include <string>
#include <string_view>

#include "io/toml_reader.h"
#include "simulation/simulator.h"

namespace hydroservo {

/// Reads a scenario from TOML text; `file` names it in messages. Absent keys keep the defaults of
/// DefaultScenario(); unknown keys, wrong types and values that break a rule are errors.
/// @throws ScenarioError whose message starts with "FILE:LINE:COLUMN:" and names the key.
Scenario ParseScenario(std::string_view text, const std::string& file);

/// Reads a scenario from a parsed TOML table, as ParseScenario does. Messages give the line and
/// column of the nodes that came from a file; a node set in code has none, so they name only
/// `file`.
/// @throws ScenarioError naming the key.
Scenario ScenarioFromTable(const toml::table& doc, const std::string& file);

/// The text of a scenario file.
/// @throws ScenarioError when the path is a folder, cannot be read, is not TOML or is empty.
std::string ReadScenarioText(const std::string& path);

/// Reads a scenario file.
/// @throws ScenarioError when the file cannot be read or is not a valid scenario.
Scenario LoadScenario(const std::string& path);

}  // namespace hydroservo
