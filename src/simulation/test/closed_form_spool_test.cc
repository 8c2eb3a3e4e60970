// The spool in closed form (SpoolValve::Advance, SolverOptions::spool_in_closed_form): the
// closed form against a small-step rk4 of the spool's own ODE for each damping regime, and whole
// runs on a servo valve 1000 times faster than the paper's (w_e = 102,760 rad/s, where dopri5 on
// the stepped spool is held to its stability bound) against fixed-step rk4 with the spool stepped
// at h = 5e-7 s, far inside its stability bound of 2.8 / w_e = 2.7e-5 s.
//
// The run's bound is a tenth of a position tolerance (1e-8 m); the closed form measures 6e-10 m
// over 0.6 s. A first
// step that crosses the flow's fast transient after a command change (what response_time_s
// prevents) was measured 2.6e-6 m off, and a wrong command or event is off by millimetres.

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "io/scenario_file.h"
#include "model/spool_valve.h"
#include "simulation/simulator.h"
#include "simulation/solver_choice.h"

namespace hydroservo {
namespace {

constexpr double kMaxSpoolM = 2.38e-4;
constexpr double kMaxCommandV = 10.0;

// x_v'' = w^2 (k u - x_v) - 2 zeta w x_v' by rk4 at `steps` steps over dt_s.
std::array<double, 2> SteppedSpool(const SpoolDynamics& d, double x, double v, double u,
                                   double dt_s, int steps) {
  const double w = d.natural_frequency_rad_s, k = d.max_spool_position_m / d.max_command_v;
  const auto f = [&](double p, double q) {
    return std::array<double, 2>{q, w * w * (k * u - p) - 2.0 * d.damping_ratio * w * q};
  };
  const double h = dt_s / steps;
  for (int i = 0; i < steps; ++i) {
    const auto k1 = f(x, v);
    const auto k2 = f(x + 0.5 * h * k1[0], v + 0.5 * h * k1[1]);
    const auto k3 = f(x + 0.5 * h * k2[0], v + 0.5 * h * k2[1]);
    const auto k4 = f(x + h * k3[0], v + h * k3[1]);
    x += h / 6.0 * (k1[0] + 2.0 * k2[0] + 2.0 * k3[0] + k4[0]);
    v += h / 6.0 * (k1[1] + 2.0 * k2[1] + 2.0 * k3[1] + k4[1]);
  }
  return {x, v};
}

TEST(SpoolAdvance, AgreesWithTheSteppedOdeInEveryDampingRegime) {
  for (double zeta : {0.05, 0.7, 1.0 - 1e-9, 1.0, 1.0 + 1e-9, 3.0, 700.0}) {
    const SpoolDynamics d{kMaxSpoolM, 102.76, zeta, kMaxCommandV};
    const SpoolValve spool(d, 3);
    for (double dt_s : {1e-4, 1e-3, 2e-2}) {
      StateVector x{0, 0, 0, -1e-4, 3e-3};
      spool.Advance(x, 4.0, kSpoolFree, dt_s);
      const auto ref = SteppedSpool(d, -1e-4, 3e-3, 4.0, dt_s, 20000);
      EXPECT_NEAR(x[3], ref[0], 1e-13) << "zeta " << zeta << " dt " << dt_s;
      EXPECT_NEAR(x[4], ref[1], 1e-11) << "zeta " << zeta << " dt " << dt_s;
    }
  }
}

TEST(SpoolAdvance, ComposesSaturatesHoldsAndNeverOverflows) {
  const SpoolValve spool({kMaxSpoolM, 102.76, 0.7, kMaxCommandV}, 3);
  StateVector once{0, 0, 0, 5e-5, 0.0}, twice = once;
  spool.Advance(once, 3.0, kSpoolFree, 7e-3);
  spool.Advance(twice, 3.0, kSpoolFree, 3e-3);
  spool.Advance(twice, 3.0, kSpoolFree, 4e-3);
  EXPECT_NEAR(once[3], twice[3], 1e-18);
  EXPECT_NEAR(once[4], twice[4], 1e-15);
  // A command beyond the valve's range drives it to the same target as the range's end.
  StateVector high{0, 0, 0, 0.0, 0.0}, end = high;
  spool.Advance(high, 50.0, kSpoolFree, 1e-3);
  spool.Advance(end, kMaxCommandV, kSpoolFree, 1e-3);
  EXPECT_EQ(high[3], end[3]);
  // Held at a stop it stays.
  StateVector held{0, 0, 0, kMaxSpoolM, 0.0};
  spool.Advance(held, -10.0, kSpoolAtPositiveStop, 1e-3);
  EXPECT_EQ(held[3], kMaxSpoolM);
  // Overdamped over a long time: the cosh and sinh of beta t alone would overflow.
  const SpoolValve slow({kMaxSpoolM, 1e5, 700.0, kMaxCommandV}, 3);
  StateVector x{0, 0, 0, 0.0, 0.0};
  slow.Advance(x, 5.0, kSpoolFree, 10.0);
  EXPECT_NEAR(x[3], 0.5 * kMaxSpoolM, 1e-12);
  EXPECT_NEAR(x[4], 0.0, 1e-15);
  // Underdamped over a thousand natural periods: decayed onto the target, nothing left over.
  const SpoolValve fast({kMaxSpoolM, 1e5, 0.01, kMaxCommandV}, 3);
  StateVector y{0, 0, 0, -2e-4, 1.0};
  fast.Advance(y, -2.0, kSpoolFree, 10.0);
  EXPECT_NEAR(y[3], -0.2 * kMaxSpoolM, 1e-18);
  EXPECT_NEAR(y[4], 0.0, 1e-15);
}

// At a large damping ratio the slow pole is w / (zeta + sqrt(zeta^2 - 1)); started on the slow
// mode alone (x_v' = -lambda e) the spool follows e^{-lambda t} exactly. The difference form
// a - beta loses 6e-5 of it at zeta = 1e6.
TEST(SpoolAdvance, FollowsTheSlowPoleOfAHeavilyDampedSpool) {
  const double w = 102.76, zeta = 1e6;
  const double lambda = w / (zeta + std::sqrt(zeta * zeta - 1.0));
  const SpoolValve spool({kMaxSpoolM, w, zeta, kMaxCommandV}, 3);
  const double e0 = 1e-4, dt_s = 1000.0;
  StateVector x{0, 0, 0, e0, -lambda * e0};
  spool.Advance(x, 0.0, kSpoolFree, dt_s);
  EXPECT_NEAR(x[3] / e0, std::exp(-lambda * dt_s), 1e-12);
}

// Both sides of the overdamped form's switch (beta t = 1) give one trajectory.
TEST(SpoolAdvance, IsContinuousAcrossItsOverdampedBranches) {
  const double w = 102.76, zeta = 1.5, beta = w * std::sqrt(zeta * zeta - 1.0);
  const SpoolValve spool({kMaxSpoolM, w, zeta, kMaxCommandV}, 3);
  StateVector below{0, 0, 0, 1e-4, 0.02}, above = below;
  spool.Advance(below, 2.0, kSpoolFree, (1.0 - 1e-12) / beta);
  spool.Advance(above, 2.0, kSpoolFree, (1.0 + 1e-12) / beta);
  EXPECT_NEAR(below[3], above[3], 1e-15);
  EXPECT_NEAR(below[4], above[4], 1e-13);
}

// FirstContact's bracket: clear at its start, on or past a stop at its end.
void ExpectBracket(const SpoolValve& spool, const StateVector& x, double command_v,
                   const SpoolValve::ContactBracket& c) {
  StateVector from = x, to = x;
  spool.Advance(from, command_v, kSpoolFree, c.from_s);
  spool.Advance(to, command_v, kSpoolFree, c.to_s);
  EXPECT_LT(c.from_s, c.to_s);
  EXPECT_GT(spool.Clearance(from), 0.0);
  EXPECT_LE(spool.Clearance(to), 0.0);
}

TEST(SpoolFirstContact, FindsASwingToTheStopAndBackBetweenClearEnds) {
  const SpoolValve spool({kMaxSpoolM, 1e5, 0.1, kMaxCommandV}, 3);
  // From rest at -0.9 x_v,max toward a target at 0.9: the first swing overshoots past +x_v,max,
  // then rings back inside; both ends of a 2 ms span are clear.
  const StateVector x{0, 0, 0, -0.9 * kMaxSpoolM, 0.0};
  StateVector end = x;
  spool.Advance(end, 9.0, kSpoolFree, 2e-3);
  ASSERT_GT(spool.Clearance(end), 0.0);
  const auto c = spool.FirstContact(x, 9.0, 2e-3);
  ASSERT_TRUE(c.has_value());
  ExpectBracket(spool, x, 9.0, *c);
  EXPECT_NEAR(c->to_s, spool.half_damped_period_s(), 1e-9);  // the first turning point
  // A horizon that ends before the first turning point sees no contact yet.
  EXPECT_FALSE(spool.FirstContact(x, 9.0, 0.5 * spool.half_damped_period_s()).has_value());
  // A small step leaves the ringing inside the stops: the envelope ends the search.
  EXPECT_FALSE(spool.FirstContact(x, -8.0, 1.0).has_value());
}

TEST(SpoolFirstContact, FromAStopItLooksOnlyPastHalfItsFirstSwing) {
  const SpoolValve spool({kMaxSpoolM, 1e5, 0.05, kMaxCommandV}, 3);
  // Released from the positive stop toward -0.95 x_v,max: it swings onto the negative stop.
  const StateVector x{0, 0, 0, kMaxSpoolM, 0.0};
  const auto c = spool.FirstContact(x, -9.5, 1e-3);
  ASSERT_TRUE(c.has_value());
  ExpectBracket(spool, x, -9.5, *c);
  // A horizon shorter than half the first swing: no clear start, so no bracket.
  EXPECT_FALSE(spool.FirstContact(x, -9.5, 0.25 * spool.half_damped_period_s()).has_value());
  // Pushed into the stop by a saturated command from inside: it reaches the stop.
  const StateVector inside{0, 0, 0, 0.5 * kMaxSpoolM, 0.0};
  const auto s = spool.FirstContact(inside, 20.0, 1e-3);
  ASSERT_TRUE(s.has_value());
  ExpectBracket(spool, inside, 20.0, *s);
}

// The default scenario with a servo valve 1000 times faster than the paper's.
Scenario FastValve(const std::string& solver, double duration_s,
                   const char* controller = "pd_microcontroller", const char* plant = "") {
  return ParseScenario(fmt::format("[plant]\nvalve_natural_frequency_rad_s = 102760.0\n{}\n"
                                   "[controller]\nkind = \"{}\"\n"
                                   "[simulation]\nduration_s = {}\n[solver]\n{}\n",
                                   plant, controller, duration_s, solver),
                       "fast_valve.toml");
}

TEST(ClosedFormSpool, AutoChoosesItForAFastValveUnderASampledController) {
  const SimulationResult r = Simulate(FastValve("", 0.01), {.record_signals = false});
  EXPECT_EQ(r.counters.method, SolverMethod::kDopri5);
  EXPECT_TRUE(r.solver.spool_in_closed_form);
  EXPECT_GT(r.solver.stiffness_index, kStiffnessLimit);
  EXPECT_LE(r.solver.stiffness_index_without_spool, kStiffnessLimit);
  // The default scenario's spool is slow: it is stepped, as before.
  EXPECT_FALSE(Simulate(DefaultScenario(), {.record_signals = false}).solver.spool_in_closed_form);
  // A continuous controller's command follows the state: no closed form, so rosenbrock.
  const SimulationResult c =
      Simulate(FastValve("", 0.01, "pd_continuous"), {.record_signals = false});
  EXPECT_FALSE(c.solver.spool_in_closed_form);
  EXPECT_EQ(c.counters.method, SolverMethod::kRosenbrock);
  // Stiff hydraulics get rosenbrock with the spool stepped (solver_choice.cc says why).
  const SimulationResult oil =
      Simulate(ParseScenario("[plant]\nbulk_modulus_pa = 1e13\n[simulation]\nduration_s = 0.01\n",
                             "oil.toml"),
               {.record_signals = false});
  EXPECT_EQ(oil.counters.method, SolverMethod::kRosenbrock);
  EXPECT_FALSE(oil.solver.spool_in_closed_form);
  // Moderately stiff hydraulics: a slow spool stays stepped under rosenbrock (the closed form
  // would leave dopri5 an index of 19.6), a fast one goes to the closed form all the same.
  const SimulationResult light = Simulate(
      ParseScenario("[plant]\nmass_kg = 0.00919\n[simulation]\nduration_s = 0.01\n", "m.toml"),
      {.record_signals = false});
  EXPECT_EQ(light.counters.method, SolverMethod::kRosenbrock);
  const SimulationResult both = Simulate(
      FastValve("", 0.01, "pd_microcontroller", "mass_kg = 0.0145"), {.record_signals = false});
  EXPECT_GT(both.solver.stiffness_index_without_spool, kStiffnessLimit);
  EXPECT_TRUE(both.solver.spool_in_closed_form);
}

TEST(ClosedFormSpool, FastValveRunAgreesWithSmallStepRk4) {
  const SimulationResult closed = Simulate(FastValve("", 0.6));
  const SimulationResult rk4 = Simulate(FastValve("method = \"rk4\"\nfixed_step_s = 5e-7", 0.6));
  ASSERT_TRUE(closed.counters.spool_in_closed_form);
  // The stepped spool holds dopri5 to its stability bound: 35,178 steps per simulated second.
  EXPECT_LT(closed.counters.steps, 3000);
  ASSERT_EQ(closed.signals.size(), rk4.signals.size());
  const auto& command = closed.signals.Column("command_v");
  double gap_m = 0.0, spool_gap_m = 0.0;
  for (std::size_t i = 0; i < closed.signals.size(); ++i) {
    ASSERT_EQ(command[i], rk4.signals.Column("command_v")[i]) << "row " << i;
    gap_m = std::max(gap_m, std::abs(closed.signals.Column("position_m")[i] -
                                     rk4.signals.Column("position_m")[i]));
    spool_gap_m = std::max(spool_gap_m, std::abs(closed.signals.Column("spool_position_m")[i] -
                                                 rk4.signals.Column("spool_position_m")[i]));
  }
  EXPECT_LT(gap_m, 1e-8);
  EXPECT_LT(spool_gap_m, 1e-12);  // the closed form itself, not the tolerances
  EXPECT_EQ(closed.counters.spool_stop_events, rk4.counters.spool_stop_events);
  EXPECT_GT(closed.counters.spool_stop_events, 0);
  // The run moved toward the 39 mm step: agreeing at rest proves nothing.
  EXPECT_GT(closed.signals.Column("position_m").back(), 0.03);
}

// The two-chamber press: the spool in closed form (asked of the library, on the example's own
// valve) against the stepped spool, both dopri5 at the default tolerances, through the approach;
// the bounds are one position tolerance and ten pressure tolerances.
TEST(ClosedFormSpool, PressApproachAgreesWithTheSteppedSpool) {
  Scenario stepped = LoadScenario(std::string(HYDROSERVO_EXAMPLES_DIR) + "/press_single_rod.toml");
  stepped.duration_s = 0.8;
  stepped.solver.method = SolverMethod::kDopri5;
  Scenario closed = stepped;
  closed.solver.spool_in_closed_form = true;
  const SimulationResult a = Simulate(stepped), b = Simulate(closed);
  ASSERT_TRUE(b.counters.spool_in_closed_form);
  ASSERT_FALSE(a.counters.spool_in_closed_form);
  ASSERT_EQ(a.signals.size(), b.signals.size());
  double gap_m = 0.0, gap_pa = 0.0;
  for (std::size_t i = 0; i < a.signals.size(); ++i) {
    gap_m = std::max(
        gap_m, std::abs(a.signals.Column("position_m")[i] - b.signals.Column("position_m")[i]));
    gap_pa = std::max(gap_pa, std::abs(a.signals.Column("cap_pressure_pa")[i] -
                                       b.signals.Column("cap_pressure_pa")[i]));
  }
  EXPECT_LT(gap_m, 1e-7);    // measured 3.0e-10 m
  EXPECT_LT(gap_pa, 100.0);  // measured 3.9 Pa
  EXPECT_GT(b.signals.Column("position_m").back() - b.signals.Column("position_m").front(), 0.05);
}

// The largest position gap (m) over the rows where both runs' commands agree; a command that
// parts is a failure, since the runs' samples then differ.
double PositionGapWhileCommandsAgree(const SimulationResult& a, const SimulationResult& b) {
  double gap_m = 0.0;
  for (std::size_t i = 0; i < std::min(a.signals.size(), b.signals.size()); ++i) {
    if (a.signals.Column("command_v")[i] != b.signals.Column("command_v")[i]) {
      ADD_FAILURE() << "the commands part at t = " << a.signals.Column("t_s")[i];
      break;
    }
    gap_m = std::max(
        gap_m, std::abs(a.signals.Column("position_m")[i] - b.signals.Column("position_m")[i]));
  }
  return gap_m;
}

// A lightly damped fast spool (zeta 0.01) rings for hundreds of periods after each command
// change, and against its stops: the steps follow the ringing (half a damped period while it
// lasts; without that bound the run was 1.35e-7 m off) and the closed form finds every touch
// between the steps' ends, as rk4 at 5e-7 s sees them. Measured 7e-10 m.
TEST(ClosedFormSpool, ARingingSpoolTouchesItsStopsAsRk4Sees) {
  const auto build = [](const char* solver) {
    return FastValve(solver, 0.4, "pd_microcontroller", "valve_damping_ratio = 0.01");
  };
  const SimulationResult closed = Simulate(build(""));
  const SimulationResult rk4 = Simulate(build("method = \"rk4\"\nfixed_step_s = 5e-7"));
  ASSERT_TRUE(closed.counters.spool_in_closed_form);
  EXPECT_EQ(closed.counters.spool_stop_events, rk4.counters.spool_stop_events);
  EXPECT_GT(closed.counters.spool_stop_events, 0);
  EXPECT_LT(PositionGapWhileCommandsAgree(closed, rk4), 1e-8);
}

// rk4 past its stability limit on the spool would print numbers (the stop clamps what grows):
// refused when the scenario is read, naming the key and the step that would do.
TEST(ClosedFormSpool, Rk4BeyondTheSpoolsStabilityIsRefused) {
  const auto read = [](const char* step) {
    return ParseScenario(fmt::format("[plant]\nvalve_natural_frequency_rad_s = 1e3\n"
                                     "valve_damping_ratio = 1e6\n[solver]\nmethod = \"rk4\"\n"
                                     "fixed_step_s = {}\n",
                                     step),
                         "rk4.toml");
  };
  try {
    read("5e-7");
    ADD_FAILURE() << "no refusal";
  } catch (const std::exception& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("rk4.toml: [solver] fixed_step_s: rk4 steps of "
                                               "5e-07 s exceed its stability limit on the spool"));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("at most 1.39e-09 s"));
  }
  // The spool's fast pole is 2 zeta w_e = 2e9 1/s: 2.78 / 2e9 = 1.39e-9 s is the last step.
  EXPECT_NO_THROW(read("1.3e-9"));
}

TEST(ClosedFormSpool, IsNotUsedWhereTheCommandIsNotHeld) {
  for (SolverMethod m : {SolverMethod::kRk4, SolverMethod::kBdf, SolverMethod::kRosenbrock}) {
    Scenario s = DefaultScenario();
    s.duration_s = 0.05;
    s.solver.method = m;
    s.solver.spool_in_closed_form = true;
    EXPECT_FALSE(Simulate(s, {.record_signals = false}).counters.spool_in_closed_form)
        << ToString(m);
  }
  Scenario continuous = FastValve("method = \"dopri5\"", 0.02, "pd_continuous");
  continuous.solver.spool_in_closed_form = true;
  EXPECT_FALSE(Simulate(continuous, {.record_signals = false}).counters.spool_in_closed_form);
}

}  // namespace
}  // namespace hydroservo
