// The work limit is the driver's for every stepper: the run stops at the first step past
// max_steps, with the status, the method and the work that far.

#include <array>
#include <cmath>
#include <optional>

#include <gtest/gtest.h>

#include "simulation/simulation_error.h"
#include "simulation/simulator.h"

namespace hydroservo {
namespace {

std::optional<SimulationError> StopOf(const Scenario& s) {
  try {
    Simulate(s, {.record_signals = false});
  } catch (const SimulationError& e) {
    return e;
  }
  return std::nullopt;
}

TEST(DriverTermination, EveryStepperStopsAtTheFirstStepPastMaxSteps) {
  for (SolverMethod method :
       {SolverMethod::kDopri5, SolverMethod::kRk4, SolverMethod::kRosenbrock, SolverMethod::kBdf}) {
    Scenario s = DefaultScenario();
    s.solver.method = method;
    s.solver.max_steps = 100;
    const std::optional<SimulationError> e = StopOf(s);
    ASSERT_TRUE(e.has_value()) << ToString(method);
    EXPECT_EQ(e->status(), TerminationStatus::kTooMuchWork) << ToString(method);
    EXPECT_EQ(e->solver(), ToString(method));
    EXPECT_EQ(e->steps(), 101) << ToString(method);
  }
}

TEST(DriverTermination, Rk4StopsWhereItsFixedStepsSayTheStepPastTheLimitStarts) {
  // The 1 ms samples are 100 steps of fixed_step_s = 1e-5 s: step 101 starts at the second one.
  Scenario s = DefaultScenario();
  s.solver.method = SolverMethod::kRk4;
  s.solver.fixed_step_s = 1e-5;
  s.solver.max_steps = 100;
  const std::optional<SimulationError> e = StopOf(s);
  ASSERT_TRUE(e.has_value());
  EXPECT_NEAR(e->time_s(), 1e-3, 1e-15);
}

}  // namespace
}  // namespace hydroservo
