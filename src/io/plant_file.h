#pragma once
// The scenario's `[plant]` table, of any kind, and the two-chamber plant's `[external_force]`.

#include "io/toml_reader.h"
#include "simulation/scenario.h"

namespace hydroservo {

/// `kind = "load_pressure"` (the default: a parameter set with overrides) or "two_chamber". A key
/// of the other kind is refused with a message saying which kind it belongs to.
/// @throws ScenarioError naming the file, line, key and rule.
PlantOptions ReadPlant(TomlTableReader& plant);

/// `kind = "none" | "constant" | "table" | "workpiece"` with that kind's keys.
/// @throws ScenarioError naming the file, line, key and rule.
ExternalForce ReadExternalForce(TomlTableReader& force, double half_stroke_m);

}  // namespace hydroservo
