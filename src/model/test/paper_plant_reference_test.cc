// Not a test of its own: the definition of paper_plant_reference.h (named *_test.cc so that the
// tests' CMake glob builds it into hydroservo_tests).
#include "model/test/paper_plant_reference.h"

#include "model/servo_plant.h"

namespace hydroservo::test {

std::array<double, 5> PaperPlantDerivatives(const PlantParameters& p,
                                            const std::array<double, 5>& x, double command_v) {
  const ServoPlant plant(p);
  PlantState state{x[0], x[1], x[2], x[3], x[4], 0.0};
  PlantState rate{};
  plant.Derivatives(state, command_v, SpoolMode::kFree, rate);
  return {rate[0], rate[1], rate[2], rate[3], rate[4]};
}

}  // namespace hydroservo::test
