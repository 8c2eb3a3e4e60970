// Integrator accuracy: the adaptive solver against a tight run, rk4's order, determinism.

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "io/signals_csv.h"
#include "simulation/simulation_error.h"
#include "simulation/simulator.h"

namespace hydroservo {
namespace {

// A smooth run: a 3 +- 2 V, 5 Hz sine command. The spool never crosses zero (where the orifice
// switches branch and the right-hand side has a kink) nor reaches its stop.
Scenario SmoothOpenLoop() {
  Scenario s;
  s.controller = OpenLoopOptions{Reference::Sine({3.0, 2.0, 5.0, 0.0})};
  s.duration_s = 0.2;
  s.output_step_s = 1e-3;
  return s;
}

Scenario Tight(Scenario s) {
  s.solver.method = SolverMethod::kDopri5;
  s.solver.relative_tolerance = 1e-12;
  s.solver.absolute_tolerance_scale = 1e-7;
  return s;
}

struct Errors {
  double position_m = 0, pressure_pa = 0;
};

Errors Compare(const SignalLog& a, const SignalLog& b) {
  Errors e;
  EXPECT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
    e.position_m =
        std::max(e.position_m, std::abs(a.Column("position_m")[i] - b.Column("position_m")[i]));
    e.pressure_pa = std::max(
        e.pressure_pa, std::abs(a.Column("load_pressure_pa")[i] - b.Column("load_pressure_pa")[i]));
  }
  return e;
}

TEST(Integrator, AdaptiveRunsMeetTheirTolerancesAgainstATightRun) {
  for (Scenario s : {DefaultScenario(), SmoothOpenLoop()}) {
    Scenario c = s;
    c.controller = ContinuousPdOptions{};
    for (const Scenario& run : {s, c}) {
      const Errors e = Compare(Simulate(run).signals, Simulate(Tight(run)).signals);
      // The plant's default tolerances: 1e-7 m and 5 Pa.
      EXPECT_LT(e.position_m, 10 * 1e-7);
      EXPECT_LT(e.pressure_pa, 10 * (5.0 + run.solver.relative_tolerance * 5e6));
    }
  }
}

TEST(Integrator, Rk4ConvergesAtOrderFour) {
  const Scenario base = SmoothOpenLoop();
  const SignalLog truth = Simulate(Tight(base)).signals;
  double previous = 0.0;
  for (double h : {2e-4, 1e-4, 5e-5, 2.5e-5}) {
    Scenario s = base;
    s.solver.method = SolverMethod::kRk4;
    s.solver.fixed_step_s = h;
    const double error = Compare(Simulate(s).signals, truth).pressure_pa;
    if (previous > 0.0) {
      const double order = std::log2(previous / error);
      EXPECT_GT(order, 3.7) << "h = " << h;
      EXPECT_LT(order, 4.5) << "h = " << h;
    }
    previous = error;
  }
}

TEST(Integrator, SameScenarioGivesTheSameBytes) {
  Scenario s = DefaultScenario();
  s.sensor.noise_std_v = 2e-3;  // the seeded noise generator is part of the run
  EXPECT_EQ(SignalsToCsv(Simulate(s).signals), SignalsToCsv(Simulate(s).signals));
  Scenario other = s;
  other.sensor.seed = 2;
  EXPECT_NE(SignalsToCsv(Simulate(s).signals), SignalsToCsv(Simulate(other).signals));
}

TEST(Integrator, OutputsLandOnTheUniformGrid) {
  Scenario s = DefaultScenario();
  s.output_step_s = 2.5e-4;
  s.duration_s = 0.1;
  const SignalLog log = Simulate(s).signals;
  ASSERT_EQ(log.size(), 401u);
  for (std::size_t i = 0; i < log.size(); ++i) ASSERT_DOUBLE_EQ(log.Column("t_s")[i], i * 2.5e-4);
}

}  // namespace
}  // namespace hydroservo

namespace hydroservo {
namespace {

std::string FailureOf(const Scenario& s) {
  try {
    Simulate(s);
  } catch (const SimulationError& e) {
    return e.what();
  }
  return "no error";
}

TEST(Integrator, StopsWithTheTimeTheStateAndTheCauseInsteadOfRunningOn) {
  Scenario work = DefaultScenario();
  work.solver.max_steps = 100;
  EXPECT_THAT(FailureOf(work), ::testing::HasSubstr("more than max_steps = 100 steps"));
  EXPECT_THAT(FailureOf(work), ::testing::HasSubstr("(state: position_m"));
  Scenario collapse = DefaultScenario();
  collapse.solver.min_step_s = 1e-3;  // every step the error control wants is shorter
  collapse.solver.initial_step_s = 1e-3;
  collapse.solver.relative_tolerance = 1e-12;
  EXPECT_THAT(FailureOf(collapse), ::testing::HasSubstr("the step size collapsed"));
  Scenario unstable = DefaultScenario();
  unstable.controller = ContinuousPdOptions{};
  unstable.solver.method = SolverMethod::kRk4;
  unstable.solver.fixed_step_s = 5e-3;  // beyond rk4's stability for w_h = 608 rad/s
  unstable.output_step_s = 1e-2;
  EXPECT_THAT(FailureOf(unstable), ::testing::HasSubstr("the load pressure left [-2 P_s, 2 P_s]"));
}

// An open-loop command step at an output instant under tight tolerances: the stages of a step
// that ends on the step's instant read the command there, 2 V already, and each attempt's error
// estimate failed until the step collapsed, below 1 us here (7.7e-13 s in a user's run with
// looser state tolerances). Every method runs it, and agrees with the others on the response.
TEST(Integrator, CrossesACommandStepAtAnOutputInstantUnderTightTolerances) {
  Scenario s;
  s.controller = OpenLoopOptions{Reference::Step({0.0, 2.0, 0.3})};
  s.duration_s = 0.4;
  s.output_step_s = 1e-4;
  s.solver.relative_tolerance = 1e-10;
  s.solver.absolute_tolerance_scale = 1e-5;
  std::vector<SignalLog> runs;
  for (SolverMethod m : {SolverMethod::kDopri5, SolverMethod::kRosenbrock, SolverMethod::kBdf}) {
    s.solver.method = m;
    // bdf restarts at order 1 after the jump, where it does need steps below 1 us.
    s.solver.min_step_s = m == SolverMethod::kBdf ? SolverOptions{}.min_step_s : 1e-6;
    ASSERT_EQ(FailureOf(s), "no error") << SolverName(m, false);
    runs.push_back(Simulate(s).signals);
  }
  // The piston rests until 0.3 s and then moves: the step arrived, at its instant.
  const auto& x = runs[0].Column("position_m");
  EXPECT_EQ(x[3000], 0.0);
  EXPECT_GT(x.back(), 1e-3);
  for (const SignalLog& r : runs) EXPECT_LT(Compare(r, runs[0]).position_m, 1e-8);
}

TEST(Integrator, NamesTheCommandStepWhereARunStops) {
  Scenario s;
  s.controller = OpenLoopOptions{Reference::Step({0.0, 2.0, 0.3})};
  s.duration_s = 0.4;
  s.solver.method = SolverMethod::kDopri5;
  // At rest until the step, and then a response that needs shorter steps than the minimum.
  s.solver.min_step_s = 1e-3;
  s.solver.relative_tolerance = 1e-12;
  s.solver.absolute_tolerance_scale = 1e-5;
  EXPECT_THAT(FailureOf(s),
              ::testing::HasSubstr("The valve command changes abruptly at t = 0.3 s"));
  EXPECT_THAT(FailureOf(s), ::testing::HasSubstr("[command]"));
  s.controller = ContinuousPdOptions{};
  s.reference = Reference::Step({0.0, 0.01, 0.3});
  EXPECT_THAT(FailureOf(s), ::testing::HasSubstr("[reference]"));
}

// rk4 lands on the output grid only when something records it: a run that records nothing (a
// bench, a sweep's metrics-only run) once stepped 0 s at t = 0 until max_steps.
TEST(Rk4, RunsWithoutRecordingAsItDoesRecording) {
  Scenario s = DefaultScenario();
  s.duration_s = 0.05;
  s.solver.method = SolverMethod::kRk4;
  const SimulationResult recorded = Simulate(s), bare = Simulate(s, {.record_signals = false});
  EXPECT_EQ(bare.counters.steps, recorded.counters.steps);
  EXPECT_EQ(bare.counters.controller_samples, recorded.counters.controller_samples);
  EXPECT_EQ(bare.counters.rhs_evaluations, recorded.counters.rhs_evaluations);
  EXPECT_EQ(bare.counters.spool_stop_events, recorded.counters.spool_stop_events);
}

}  // namespace
}  // namespace hydroservo
