// The two-chamber plant in closed loop, against the paper's plant and against steady states
// solved independently.

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "model/two_chamber_derived.h"
#include "simulation/simulator.h"

namespace hydroservo {
namespace {

// The paper's loop (microcontroller PD, 39 mm step) on the paper's plant with a stroke its V_t can
// hold, and on that plant's symmetric two-chamber equivalent starting at P1 = P2 = P_s / 2.
struct PaperPair {
  Scenario paper, two_chamber;
};

PaperPair PaperStepOnBothPlants() {
  PaperPair pair;
  PlantParameters p = ParameterSet("paper-5.2");
  p.half_stroke_m = 0.05;  // V_t / A = 0.102 m: the paper's 200 mm stroke does not fit its V_t
  pair.paper = DefaultScenario();
  pair.paper.plant = p;
  pair.two_chamber = pair.paper;
  pair.two_chamber.plant = TwoChamberOptions{SymmetricTwoChamber(p), {}};
  pair.two_chamber.initial_state.Set("cap_pressure_pa", p.supply_pressure_pa / 2);
  pair.two_chamber.initial_state.Set("rod_pressure_pa", p.supply_pressure_pa / 2);
  return pair;
}

TEST(TwoChamberRun, SymmetricPlantFollowsThePapersStepWithinOnePercent) {
  const PaperPair pair = PaperStepOnBothPlants();
  const SignalLog a = Simulate(pair.paper).signals, b = Simulate(pair.two_chamber).signals;
  ASSERT_EQ(a.size(), b.size());
  const auto xa = a.Column("position_m"), xb = b.Column("position_m");
  const auto pl = a.Column("load_pressure_pa"), p1 = b.Column("cap_pressure_pa"),
             p2 = b.Column("rod_pressure_pa");
  double worst_m = 0.0, worst_pa = 0.0, sum_pa = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    worst_m = std::max(worst_m, std::abs(xa[i] - xb[i]));
    worst_pa = std::max(worst_pa, std::abs(pl[i] - (p1[i] - p2[i])));
    sum_pa += std::abs(pl[i]);
  }
  std::printf(
      "two-chamber vs paper plant on the 39 mm step: position %.3g mm (%.2g %% of the step), "
      "P1 - P2 vs P_L %.3g MPa\n",
      1e3 * worst_m, 100 * worst_m / 0.039, 1e-6 * worst_pa);
  // The residual is the volumes: the paper holds each chamber at V_t / 2, the two-chamber plant
  // lets them follow the piston (V1 = V_t/2 + A x), so its oil spring softens on the way out and
  // the hydraulic mode shifts. The valve, not the oil, sets the motion: the position stays within
  // 1 % of the step.
  EXPECT_LT(worst_m, 0.01 * 0.039);
  // Both settle at the same load pressure, the friction's F_c / A (near zero), and P1 + P2 = P_s.
  EXPECT_NEAR(pl[a.size() - 1], p1[b.size() - 1] - p2[b.size() - 1], 2e4);
  EXPECT_NEAR(p1[b.size() - 1] + p2[b.size() - 1], 5e6, 5e4);
}

// A single-rod cylinder held fully open: the steady speeds extending and retracting against the
// closed form of two_chamber_derived.h (regularization, leakage and friction neglected there: the
// run keeps them small).
TEST(TwoChamberRun, FullOpeningSpeedsMatchTheClosedFormBothWays) {
  TwoChamberOptions o;
  o.parameters.coulomb_friction_n = 0.0;
  o.parameters.viscous_friction_n_s_per_m = 0.0;
  o.parameters.internal_leakage_m3_per_s_pa = 0.0;
  o.parameters.transition_pressure_pa = 1e3;
  const TwoChamberDerived d = DeriveTwoChamber(o.parameters);
  for (double command_v : {10.0, -10.0}) {
    Scenario s;
    s.plant = o;
    s.controller = OpenLoopOptions{Reference::Step({command_v, command_v, 0.0})};
    s.duration_s = 0.25;
    s.initial_state.Set("position_m", command_v > 0 ? -0.09 : 0.09);
    const SignalLog log = Simulate(s).signals;
    const double v = log.Column("velocity_m_s").back();
    const double expected = command_v > 0 ? d.extend_speed_m_s : -d.retract_speed_m_s;
    EXPECT_NEAR(v / expected, 1.0, 1e-3) << "command " << command_v << " V";
  }
}

// Each chamber's oil: the volume that flowed in through the edges minus the leakage equals the
// chamber's growth plus its compression, integrated over a run (trapezoids on the 0.1 ms grid).
TEST(TwoChamberRun, EachChambersOilVolumeBalances) {
  TwoChamberOptions o;
  o.parameters.internal_leakage_m3_per_s_pa = 1e-12;
  o.parameters.external_leakage_m3_per_s_pa = 2e-13;
  Scenario s;
  s.plant = o;
  s.controller = OpenLoopOptions{Reference::Sine({0.0, 4.0, 3.0, 0.0})};
  s.duration_s = 0.6;
  s.output_step_s = 1e-4;
  s.solver.relative_tolerance = 1e-9;
  s.solver.absolute_tolerance_scale = 1e-3;
  const TwoChamberParameters& p = o.parameters;
  s.initial_state.Set("cap_pressure_pa", 4e6);
  s.initial_state.Set("rod_pressure_pa", 6e6);
  const SignalLog log = Simulate(s).signals;
  const auto t = log.Column("t_s"), x = log.Column("position_m"),
             p1 = log.Column("cap_pressure_pa"), p2 = log.Column("rod_pressure_pa"),
             qpa = log.Column("q_pa_m3_s"), qat = log.Column("q_at_m3_s"),
             qpb = log.Column("q_pb_m3_s"), qbt = log.Column("q_bt_m3_s");
  // Net inflow of oil mass, as volume at the reference density: V' + V P' / beta per chamber.
  double in1 = 0.0, in2 = 0.0, store1 = 0.0, store2 = 0.0;
  const auto v1 = [&](std::size_t i) {
    return p.cap_dead_volume_m3 + p.cap_area_m2 * (p.half_stroke_m + x[i]);
  };
  const auto v2 = [&](std::size_t i) {
    return p.rod_dead_volume_m3 + p.rod_side_area_m2 * (p.half_stroke_m - x[i]);
  };
  const auto q1 = [&](std::size_t i) {
    return qpa[i] - qat[i] - p.internal_leakage_m3_per_s_pa * (p1[i] - p2[i]) -
           p.external_leakage_m3_per_s_pa * p1[i];
  };
  const auto q2 = [&](std::size_t i) {
    return qpb[i] - qbt[i] + p.internal_leakage_m3_per_s_pa * (p1[i] - p2[i]) -
           p.external_leakage_m3_per_s_pa * p2[i];
  };
  for (std::size_t i = 1; i < t.size(); ++i) {
    const double dt = t[i] - t[i - 1];
    in1 += 0.5 * dt * (q1(i) + q1(i - 1));
    in2 += 0.5 * dt * (q2(i) + q2(i - 1));
    // dV + V dP / beta, with V at the interval's middle.
    store1 +=
        v1(i) - v1(i - 1) + 0.5 * (v1(i) + v1(i - 1)) * (p1[i] - p1[i - 1]) / p.bulk_modulus_pa;
    store2 +=
        v2(i) - v2(i - 1) + 0.5 * (v2(i) + v2(i - 1)) * (p2[i] - p2[i - 1]) / p.bulk_modulus_pa;
  }
  double moved_m3 = 0.0;
  for (std::size_t i = 1; i < t.size(); ++i) moved_m3 += std::abs(v1(i) - v1(i - 1));
  ASSERT_GT(moved_m3, 1e-5);  // the run moves oil
  EXPECT_NEAR(in1, store1, 1e-4 * moved_m3);
  EXPECT_NEAR(in2, store2, 1e-4 * moved_m3);
}

}  // namespace
}  // namespace hydroservo
