#pragma once
// The scenario's `[supply]` table (DESIGN.md section 2c).

#include "io/toml_reader.h"
#include "model/supply_options.h"

namespace hydroservo {

/// `kind = "constant"` (no other key), `"pump"` with model/supply_options.h's pump keys, or
/// `"pressure_compensated"` with those and the compensator's, each checked against its rule, then
/// the rules between them on the plant's defaults; a key of another kind is refused by name.
/// @throws ScenarioError naming the file, line, key and rule.
SupplyOptions ReadSupply(TomlTableReader& supply, const SupplyPlantContext& plant);

}  // namespace hydroservo
