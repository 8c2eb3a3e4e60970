#pragma once
// The paper plant's right-hand side behind a plain function, for the two-chamber plant's tests:
// servo_plant.h declares its own SpoolMode, which spool_valve.h's clashes with, so the two plants'
// headers cannot meet in one translation unit until the paper plant is ported onto Plant.

#include <array>

#include "model/parameters.h"

namespace hydroservo::test {

/// dx/dt of ServoPlant in its free spool mode: x = (position, velocity, P_L, spool, spool
/// velocity).
std::array<double, 5> PaperPlantDerivatives(const PlantParameters& p,
                                            const std::array<double, 5>& x, double command_v);

}  // namespace hydroservo::test
