// The right-hand side the steppers integrate: the plant's derivatives, 0 past them (a stepper's
// stage buffers hold anything), the controller's states excepted.

#include <cstddef>
#include <limits>

#include <gtest/gtest.h>

#include "model/load_pressure_plant.h"
#include "model/parameters.h"
#include "simulation/command_law.h"
#include "simulation/plant_system.h"
#include "simulation/solver_options.h"

namespace hydroservo {
namespace {

TEST(PlantSystem, GivesThePlantsDerivativesAndZeroPastThemWhateverTheBufferHeld) {
  const LoadPressurePlant plant(ParameterSet("paper-5.2"));
  SolverCounters counters;
  const CommandLaw law{2.5, nullptr};
  PlantSystem f;
  f.plant = &plant;
  f.integrated_states = plant.states().size();
  f.law = &law;
  f.counters = &counters;
  const StateVector x{0.01, 0.05, 1e6, 1e-4, 0.02, 0.0, 0.0, 0.0};
  StateVector direct{};
  plant.Derivatives(0.0, x, 2.5, kSpoolFree, direct);
  StateVector deriv;
  deriv.fill(std::numeric_limits<double>::quiet_NaN());
  f(0.0, x, deriv);
  for (std::size_t i = 0; i < plant.states().size(); ++i) {
    EXPECT_EQ(deriv[i], direct[i]) << i;
    EXPECT_NE(deriv[i], 0.0) << i;  // each state moves at this point
  }
  for (std::size_t i = plant.states().size(); i < kMaxStates; ++i) EXPECT_EQ(deriv[i], 0.0) << i;
  EXPECT_EQ(counters.rhs_evaluations, 1);
}

}  // namespace
}  // namespace hydroservo
