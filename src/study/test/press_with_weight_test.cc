// A press whose tool weighs on the part beside the workpiece's spring ([[external_force]]: a
// constant -2 kN and the workpiece): the part carries what the piston holds plus the weight.
// The verdict and the dwell metrics report the part's force, k_w (x - x_w), not the external
// forces' sum (which once read "held, 5000 N" while the part carried 7000 N), and judge it
// against its target, the setpoint less the weight (against the setpoint itself no setpoint could
// be held); the force loop's press point is where the sum is the setpoint.

#include <string>

#include <gtest/gtest.h>

#include "io/scenario_file.h"
#include "simulation/force_metrics.h"
#include "simulation/simulator.h"
#include "study/loop_models.h"

namespace hydroservo {
namespace {

constexpr double kWeightN = -2000.0;

Scenario WithWeight() {
  Scenario s = LoadScenario(std::string(HYDROSERVO_EXAMPLES_DIR) + "/press_single_rod.toml");
  ExternalForces& f = std::get<TwoChamberOptions>(s.plant).external_force;
  ExternalForce weight;
  weight.kind = ExternalForceKind::kConstant;
  weight.force_n = kWeightN;
  f.terms.insert(f.terms.begin(), weight);
  return s;
}

TEST(PressWithWeight, TheVerdictJudgesThePartsForceNotTheSum) {
  const Scenario s = WithWeight();
  const PressCycleOptions& c = std::get<PressCycleOptions>(s.controller);
  const ExternalForce& part = *std::get<TwoChamberOptions>(s.plant).external_force.workpiece();
  const SimulationResult r = Simulate(s);
  const std::optional<ForceMetrics> m = ComputeForceMetrics(r.signals, PressDwell(s));
  ASSERT_TRUE(m && m->dwell && m->press);
  // The piston holds the setpoint against the sum, so the part carries the setpoint less the
  // (negative) weight: 7 kN, by its own law on the logged position.
  // Half-way through the dwell: the part's force there by its law, k_w (x - x_w) (at rest, no
  // damping), against the setpoint less the weight.
  const auto t = r.signals.Column("t_s"), x = r.signals.Column("position_m");
  std::size_t in_dwell = 0;
  while (t[in_dwell] < m->dwell->start_s + 0.5 * m->dwell->covered_s) ++in_dwell;
  EXPECT_NEAR(part.workpiece_stiffness_n_per_m * (x[in_dwell] - part.workpiece_position_m),
              c.press_force_n - kWeightN, c.dwell_band_n);
  EXPECT_NEAR(m->dwell->mean_external_force_n, c.press_force_n - kWeightN, c.dwell_band_n);
  EXPECT_EQ(m->press->outcome, PressOutcome::kHeld) << m->press->reason;
  EXPECT_NE(m->press->reason.find("less the other external forces"), std::string::npos)
      << m->press->reason;
  EXPECT_GT(m->press->peak_force_n, c.press_force_n - kWeightN - c.dwell_band_n);
  // The sum the external_force_n column logs is the setpoint: what the old verdict read.
  const auto sum = r.signals.Column("external_force_n");
  EXPECT_NEAR(sum[in_dwell], c.press_force_n, c.dwell_band_n);
}

TEST(PressWithWeight, ThePressPointIsWhereTheForcesSumToTheSetpoint) {
  const Scenario s = WithWeight();
  const PressCycleOptions& c = std::get<PressCycleOptions>(s.controller);
  const ExternalForce& part = *std::get<TwoChamberOptions>(s.plant).external_force.workpiece();
  EXPECT_NEAR(
      PressPositionM(s),
      part.workpiece_position_m + (c.press_force_n - kWeightN) / part.workpiece_stiffness_n_per_m,
      1e-9);
}

}  // namespace
}  // namespace hydroservo
