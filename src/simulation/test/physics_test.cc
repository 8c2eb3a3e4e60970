// The simulator against analytic solutions of the model's parts.

#include <cmath>

#include <gtest/gtest.h>

#include "model/derived.h"
#include "simulation/simulator.h"
#include "simulation/test/signal_rows.h"

namespace hydroservo {
namespace {

Scenario OpenLoop(double command_v, double duration_s, double output_step_s) {
  Scenario s;
  s.controller = OpenLoopOptions{Reference::Step({command_v, command_v, 0.0})};
  s.duration_s = duration_s;
  s.output_step_s = output_step_s;
  return s;
}

// Free second-order spool response from (x0, v0) towards target: x'' = w^2 (target - x) - 2 z w x'.
double SpoolResponse(double w, double z, double target, double x0, double v0, double t) {
  const double wd = w * std::sqrt(1 - z * z);
  const double e0 = x0 - target;
  const double b = (v0 + z * w * e0) / wd;
  return target + std::exp(-z * w * t) * (e0 * std::cos(wd * t) + b * std::sin(wd * t));
}

TEST(Physics, ValveFullyOpenNoLoadMovesAtTheOrificeSpeed) {
  // Held open, the piston cruises where A v = Q_L(x_v,max, P_L) - C_tm P_L and the load pressure
  // only overcomes Coulomb friction: P_L = F_c / A.
  Scenario s = OpenLoop(10.0, 0.3, 1e-3);
  const SimulationResult r = Simulate(s);
  const PlantParameters& p = std::get<PlantParameters>(s.plant);
  const double pl = p.coulomb_friction_n / p.piston_area_m2;
  const double flow = Derive(p).c0 * p.max_spool_position_m * std::sqrt(p.supply_pressure_pa - pl);
  const double v_expected = (flow - p.leakage_m3_per_s_pa * pl) / p.piston_area_m2;
  const SignalRow last = Rows(r.signals).back();
  // Regularization error ~ (p_cr / P_s)^2 / 4 = 1e-4.
  EXPECT_NEAR(last.velocity_m_s / v_expected, 1.0, 2e-4);
  EXPECT_NEAR(last.load_pressure_pa, pl, 0.5);
  EXPECT_EQ(last.spool_position_m, p.max_spool_position_m);
}

TEST(Physics, BlockedPistonPressureRisesAsTheIntegratedPressureEquation) {
  // v = 0 (a mass so large it cannot move), no leakage, spool held open:
  // dP/dt = gamma x_v sqrt(P_s - P), so sqrt(P_s - P) = sqrt(P_s) - gamma x_v t / 2.
  Scenario s = OpenLoop(10.0, 0.006, 1e-4);
  std::get<PlantParameters>(s.plant).mass_kg = 1e12;
  std::get<PlantParameters>(s.plant).leakage_m3_per_s_pa = 0.0;
  std::get<PlantParameters>(s.plant).transition_pressure_pa =
      1e3;  // regularization negligible above 1e5 Pa of drop
  s.initial_state.Set("spool_position_m", std::get<PlantParameters>(s.plant).max_spool_position_m);
  const SimulationResult r = Simulate(s);
  const double k = Derive(std::get<PlantParameters>(s.plant)).gamma *
                   std::get<PlantParameters>(s.plant).max_spool_position_m;
  const double ps = std::get<PlantParameters>(s.plant).supply_pressure_pa;
  int compared = 0;
  for (const SignalRow& row : Rows(r.signals)) {
    const double root = std::sqrt(ps) - 0.5 * k * row.t_s;
    if (root * root < 1e5) break;
    EXPECT_NEAR(row.load_pressure_pa, ps - root * root, 1e-5 * ps) << "t = " << row.t_s;
    ++compared;
  }
  EXPECT_GT(compared, 40);
  EXPECT_LT(std::abs(r.signals.Column("position_m").back()), 1e-9);
}

TEST(Physics, SpoolStepFollowsTheSecondOrderResponse) {
  Scenario s = OpenLoop(5.0, 0.1, 1e-4);  // 4.6 % overshoot stays clear of the stop
  const SimulationResult r = Simulate(s);
  const PlantParameters& p = std::get<PlantParameters>(s.plant);
  const double target = 5.0 * p.spool_gain_m_per_v();
  for (const SignalRow& row : Rows(r.signals)) {
    const double expected = SpoolResponse(p.valve_natural_frequency_rad_s, p.valve_damping_ratio,
                                          target, 0.0, 0.0, row.t_s);
    ASSERT_NEAR(row.spool_position_m, expected, 1e-9) << "t = " << row.t_s;
  }
  EXPECT_EQ(r.counters.spool_stop_events, 0);
}

TEST(Physics, SpoolStopCapturesAtTheExactCrossingAndReleasesWhenPulledBack) {
  // Command 10 V: the free response would overshoot x_v,max at w_d t = pi - atan(sqrt(1-z^2)/z);
  // the stop catches it there. At t = 0.1 s the command drops to 5 V and the spool leaves the stop
  // with zero velocity, then follows the free response from (x_v,max, 0).
  Scenario s;
  s.controller = OpenLoopOptions{Reference::Step({10.0, 5.0, 0.1})};
  s.duration_s = 0.2;
  s.output_step_s = 1e-5;
  const SimulationResult r = Simulate(s);
  const PlantParameters& p = std::get<PlantParameters>(s.plant);
  const double w = p.valve_natural_frequency_rad_s, z = p.valve_damping_ratio;
  const double wd = w * std::sqrt(1 - z * z);
  const double t_capture = (M_PI - std::atan(std::sqrt(1 - z * z) / z)) / wd;
  const double x_max = p.max_spool_position_m;
  for (const SignalRow& row : Rows(r.signals)) {
    ASSERT_LE(row.spool_position_m, x_max);
    if (row.t_s < t_capture - 1e-9) {
      ASSERT_NEAR(row.spool_position_m, SpoolResponse(w, z, x_max, 0, 0, row.t_s), 1e-10);
      ASSERT_LT(row.spool_position_m, x_max);
    } else if (row.t_s <= 0.1) {
      ASSERT_EQ(row.spool_position_m, x_max) << "t = " << row.t_s;
    } else {
      const double expected = SpoolResponse(w, z, 0.5 * x_max, x_max, 0, row.t_s - 0.1);
      ASSERT_NEAR(row.spool_position_m, expected, 1e-10) << "t = " << row.t_s;
    }
  }
  EXPECT_EQ(r.counters.spool_stop_events, 2);
}

TEST(Physics, SpoolThatGrazesTheStopInsideOneStepIsCaught) {
  // The free response would peak 1e-4 x_v,max beyond the stop for about 1.4 ms; loose tolerances
  // make the steps longer than that. The stop catches the spool and, since the command pulls it
  // back, releases it at once.
  const PlantParameters p;
  const double overshoot = std::exp(-M_PI * p.valve_damping_ratio /
                                    std::sqrt(1 - p.valve_damping_ratio * p.valve_damping_ratio));
  Scenario s = OpenLoop(10.0 * 1.0001 / (1.0 + overshoot), 0.2, 1e-2);
  s.solver.relative_tolerance = 1e-2;  // steps of about 5 ms: the end points both miss the stop
  s.solver.absolute_tolerance_scale = 1e4;
  const SimulationResult r = Simulate(s);
  EXPECT_EQ(r.counters.spool_stop_events, 2);
  for (const SignalRow& row : Rows(r.signals))
    ASSERT_LE(row.spool_position_m, p.max_spool_position_m);
}

TEST(Physics, LoadPressureStaysWithinSupplyWhenThePistonIsDrivenAgainstTheValve) {
  // The piston moving at speed into a valve that reverses: P_L is bounded by backflow.
  Scenario s;
  s.controller = OpenLoopOptions{Reference::Step({10.0, -10.0, 0.05})};
  s.duration_s = 0.15;
  const SimulationResult r = Simulate(s);
  for (const SignalRow& row : Rows(r.signals))
    ASSERT_LT(std::abs(row.load_pressure_pa),
              1.05 * std::get<PlantParameters>(s.plant).supply_pressure_pa);
}

}  // namespace
}  // namespace hydroservo
