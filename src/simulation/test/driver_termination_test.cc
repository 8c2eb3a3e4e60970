// The work limit is the driver's for every stepper: the run stops at the first step past
// max_steps, with the status, the method and the work that far.

#include <array>
#include <cmath>

#include <gtest/gtest.h>

#include "simulation/simulation_error.h"
#include "simulation/simulator.h"

namespace hydroservo {
namespace {

// The run as a sweep sees it: a stop is a result, with the work up to it.
SimulationResult StopOf(const Scenario& s) {
  return Simulate(s, {.record_signals = false, .return_stopped_run = true});
}

TEST(DriverTermination, EveryStepperStopsAtTheFirstStepPastMaxSteps) {
  for (SolverMethod method :
       {SolverMethod::kDopri5, SolverMethod::kRk4, SolverMethod::kRosenbrock, SolverMethod::kBdf}) {
    Scenario s = DefaultScenario();
    s.solver.method = method;
    s.solver.max_steps = 100;
    const SimulationResult r = StopOf(s);
    EXPECT_EQ(r.status, TerminationStatus::kTooMuchWork) << ToString(method);
    EXPECT_EQ(r.counters.method, method);
    EXPECT_EQ(r.counters.steps, 101) << ToString(method);
  }
}

TEST(DriverTermination, Rk4StopsWhereItsFixedStepsSayTheStepPastTheLimitStarts) {
  // The 1 ms samples are 100 steps of fixed_step_s = 1e-5 s: step 101 starts at the second one.
  Scenario s = DefaultScenario();
  s.solver.method = SolverMethod::kRk4;
  s.solver.fixed_step_s = 1e-5;
  s.solver.max_steps = 100;
  const SimulationResult r = StopOf(s);
  ASSERT_EQ(r.status, TerminationStatus::kTooMuchWork);
  EXPECT_NEAR(r.end_time_s, 1e-3, 1e-15);
}

}  // namespace
}  // namespace hydroservo
