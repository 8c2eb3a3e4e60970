#pragma once
// The scenario's `[supply]` table (DESIGN.md section 2c).

#include "io/toml_reader.h"
#include "model/supply_options.h"

namespace hydroservo {

/// `kind = "constant"` (no other key) or `"pump"` with model/supply_options.h's keys, each checked
/// against its rule, then the rules between them on the plant's defaults.
/// @throws ScenarioError naming the file, line, key and rule.
SupplyOptions ReadSupply(TomlTableReader& supply, const SupplyPlantContext& plant);

}  // namespace hydroservo
