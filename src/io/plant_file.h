#pragma once
// The scenario's `[plant]` table, of any kind, and the two-chamber plant's `[external_force]`.

#include "io/toml_reader.h"
#include "simulation/scenario.h"

namespace hydroservo {

/// `kind =` one of PlantKinds (model/plant_kinds.h), the first by default: the kind's parameter
/// set or defaults, with its table's keys over them, then its catalog keys (K::CatalogKeys), which
/// `catalog` receives for the writer; a catalog key next to the model key it stands for is
/// refused. A key of another kind is refused with a
/// message saying which kind it belongs to; any other unknown key with the keys allowed.
/// @throws ScenarioError naming the file, line, key and rule.
PlantOptions ReadPlant(TomlTableReader& plant, CatalogInputs& catalog);

/// `kind = "none" | "constant" | "table" | "workpiece"` with that kind's keys.
/// @throws ScenarioError naming the file, line, key and rule.
ExternalForce ReadExternalForce(TomlTableReader& force, double half_stroke_m);

}  // namespace hydroservo
