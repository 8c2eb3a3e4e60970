// A run that cannot go on returns its story when asked: status, message, stop time, and the
// signals up to the stop.

#include <cmath>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "simulation/components.h"
#include "simulation/simulator.h"

namespace hydroservo {
namespace {

const SimulateOptions kReturnStop{.return_stopped_run = true};

// rk4 steps of 5 ms on the continuous PD: beyond rk4's stability for w_h = 608 rad/s.
Scenario Unstable() {
  Scenario s = DefaultScenario();
  s.controller = ContinuousPdOptions{};
  s.solver.method = SolverMethod::kRk4;
  s.solver.fixed_step_s = 5e-3;
  s.output_step_s = 1e-2;
  return s;
}

SimulationError ThrownBy(const Scenario& s) {
  try {
    Simulate(s);
  } catch (const SimulationError& e) {
    return e;
  }
  throw std::logic_error("the run did not stop");
}

TEST(SimulationResult, ACompletedRunSaysSo) {
  Scenario s = DefaultScenario();
  s.duration_s = 0.05;
  const SimulationResult r = Simulate(s, kReturnStop);
  EXPECT_TRUE(r.completed());
  EXPECT_EQ(TerminationStatusName(r.status), "completed");
  EXPECT_EQ(r.end_time_s, 0.05);
  EXPECT_TRUE(r.message.empty());
  EXPECT_DOUBLE_EQ(r.signals.Column("t_s").back(), 0.05);
}

TEST(SimulationResult, ADivergingRunKeepsItsLogUpToTheStop) {
  const Scenario s = Unstable();
  const SimulationError thrown = ThrownBy(s);
  const SimulationResult r = Simulate(s, kReturnStop);
  EXPECT_EQ(r.status, TerminationStatus::kOutOfBounds);
  EXPECT_EQ(TerminationStatusName(r.status), "out_of_bounds");
  EXPECT_EQ(r.message, thrown.what());
  EXPECT_EQ(r.end_time_s, thrown.time_s());
  EXPECT_LT(r.end_time_s, s.duration_s);
  // The last row is at the stop, with the state that broke the bound: |P_L| > 2 P_s.
  const auto t = r.signals.Column("t_s");
  ASSERT_GE(t.size(), 2u);
  EXPECT_EQ(t.back(), thrown.time_s());
  EXPECT_GT(std::abs(r.signals.Column("load_pressure_pa").back()),
            2.0 * MakePlant(s)->ranges().supply_pressure_pa);
  // The rows before it are the grid's, as the same run cut short before the stop gives them.
  Scenario shorter = s;
  shorter.duration_s = t[t.size() - 2];
  const SimulationResult whole = Simulate(shorter);
  ASSERT_EQ(whole.signals.size(), t.size() - 1);
  for (const std::string& name : whole.signals.names())
    for (std::size_t i = 0; i + 1 < t.size(); ++i)
      ASSERT_EQ(whole.signals.Column(name)[i], r.signals.Column(name)[i]) << name << " row " << i;
}

TEST(SimulationResult, TheWorkLimitAndTheStepCollapseAreTheirOwnStatus) {
  Scenario work = DefaultScenario();
  work.solver.max_steps = 100;
  const SimulationResult w = Simulate(work, kReturnStop);
  EXPECT_EQ(w.status, TerminationStatus::kTooMuchWork);
  EXPECT_EQ(w.counters.steps, 101);  // the step past the limit stops the run
  EXPECT_EQ(w.signals.Column("t_s").back(), w.end_time_s);
  Scenario collapse = DefaultScenario();
  collapse.solver.min_step_s = 1e-3;  // every step the error control wants is shorter
  collapse.solver.initial_step_s = 1e-3;
  collapse.solver.relative_tolerance = 1e-12;
  const SimulationResult c = Simulate(collapse, kReturnStop);
  EXPECT_EQ(c.status, TerminationStatus::kStepCollapse);
  EXPECT_NE(c.message.find("the step size collapsed"), std::string::npos);
  // The spelling README, sweep.csv and Python document.
  EXPECT_EQ(TerminationStatusName(c.status), "step_collapse");
  // CVODE's failure at its minimum step is the same collapse, not a failure of the solver.
  collapse.solver.method = SolverMethod::kBdf;
  const SimulationResult bdf = Simulate(collapse, kReturnStop);
  EXPECT_EQ(bdf.status, TerminationStatus::kStepCollapse) << bdf.message;
}

// dopri5 does not land on the outputs, so the output step changes nothing of its stepping: a run
// with one output row per 1e7 s stops at its max_steps on the state a finely logged one does
// (it collapsed backwards at t = 0.53 s when "now" was 1e-9 of the output step, 10 samples).
TEST(SimulationResult, AnOutputStepOfMillionsOfSamplesStepsAsAFineOne) {
  Scenario coarse = DefaultScenario();
  coarse.solver.method = SolverMethod::kDopri5;
  coarse.solver.max_steps = 2000;
  coarse.duration_s = coarse.output_step_s = 1e7;
  coarse.max_samples = 1e11;  // estimated, never run: max_steps stops it after about 4 s
  Scenario fine = coarse;
  fine.duration_s = 10.0;
  fine.output_step_s = 1e-3;
  const SimulationResult a = Simulate(coarse, kReturnStop), b = Simulate(fine, kReturnStop);
  ASSERT_EQ(a.status, TerminationStatus::kTooMuchWork) << a.message;
  ASSERT_EQ(b.status, TerminationStatus::kTooMuchWork) << b.message;
  EXPECT_GT(a.end_time_s, 1.0);
  EXPECT_EQ(a.end_time_s, b.end_time_s);
  for (const std::string& name : a.signals.names())
    EXPECT_EQ(a.signals.Column(name).back(), b.signals.Column(name).back()) << name;
}

TEST(SimulationResult, APollThatThrowsStopsTheRunByTheUser) {
  Scenario s = DefaultScenario();
  s.output_step_s = 1e-3;
  int polled = 0;
  SimulateOptions o = kReturnStop;
  o.poll = [&polled] {
    if (++polled == 11) throw std::runtime_error("enough");
  };
  const SimulationResult r = Simulate(s, o);
  EXPECT_EQ(r.status, TerminationStatus::kStoppedByUser);
  EXPECT_EQ(r.message, "enough");
  ASSERT_EQ(r.signals.size(), 11u);  // t = 0 .. 10 ms, the poll's instant the last
  EXPECT_DOUBLE_EQ(r.end_time_s, 10e-3);
  EXPECT_EQ(r.signals.Column("t_s").back(), r.end_time_s);
  // Without return_stopped_run the poll's own exception reaches the caller.
  polled = 0;
  o.return_stopped_run = false;
  EXPECT_THROW(Simulate(s, o), std::runtime_error);
  EXPECT_EQ(polled, 11);
}

}  // namespace
}  // namespace hydroservo
