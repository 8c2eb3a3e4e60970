#pragma once
// A plant fed by a supply unit (DESIGN.md section 2c): the plant's states, then the supply's
// (p_s, then the relief's p_c when it lags). The plant computes its flows at p_s and returns what
// its valve draws from P; the supply unit integrates that draw. The plant itself is not edited:
// it is wrapped, and `[supply] kind = "constant"` builds no wrapper at all.

#include <memory>
#include <string>
#include <vector>

#include "model/plant.h"
#include "model/plant_kinds.h"
#include "model/supply_unit.h"

namespace hydroservo {

/// The plant of `plant`, fed by `supply`: the bare plant for kind = "constant".
/// @throws std::invalid_argument when a parameter of either violates its rule (the supply's
///         message names its `[supply]` key).
std::unique_ptr<Plant> MakeSuppliedPlant(const PlantOptions& plant, const SupplyOptions& supply);

/// What the supply takes from the plant: its P_s, bulk modulus, tank and transition pressures.
SupplyPlantContext SupplyContextOf(const PlantOptions& plant);

/// The outputs a supplied plant adds after its plant's, in this order.
enum SupplyOutput {
  kPumpFlowOutput = 0,
  kReliefFlowOutput = 1,
  kValveSupplyFlowOutput = 2,
  kAccumulatorOilVolumeOutput = 3,  ///< only with an accumulator
};

}  // namespace hydroservo
