// The press cycle fed by a pump with no accumulator (DESIGN.md 2c): the relief open through the
// dwell makes the supply node the stiffest state (beta_s dQ_rv/dp / V_s: 8.6e3 1/s at V_s = 0.1 L,
// 4.3e4 1/s at 20 cm^3). What auto runs there against an independent reference: dopri5 at
// tolerances a thousand times tighter (rtol 1e-9, every atol scaled by 1e-3), whose steps the
// stiffness holds to its stability bound, so that it is accurate, only slow.
//
// Bounds: the tested run's default tolerances are 1e-7 m on the position and 1e-6 of 10 MPa (10 Pa)
// on each pressure, plus rtol 1e-6 of the pressure itself; a global error of a few local
// tolerances over the run's 4000 samples is expected. 2e-6 m on the position (a 25th of a 12-bit
// ADC count over the 0.2 m stroke; measured 3.1e-9 m at 0.1 L and 1.14e-6 m at 20 cm^3, at the
// workpiece's contact, 1.633 s), 1 kPa on p_s (1e-4 of it; measured 14 and 184 Pa) and on each
// chamber's peak; 1 N on the workpiece's peak and dwell force (2 % of the 50 N band). A missed
// relief opening, a wrong Jacobian of the supply node or a command held over the wrong interval is
// off by far more.

#include <algorithm>
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "io/scenario_file.h"
#include "simulation/force_metrics.h"
#include "simulation/simulator.h"

namespace hydroservo {
namespace {

Scenario PumpedPress(const std::string& supply_keys) {
  const std::string press =
      ReadScenarioText(std::string(HYDROSERVO_EXAMPLES_DIR) + "/press_single_rod.toml");
  return ParseScenario(press + "\n[supply]\nkind = \"pump\"\n" + supply_keys, "pumped.toml");
}

double MaxGap(const SimulationResult& a, const SimulationResult& b, const std::string& column) {
  EXPECT_EQ(a.signals.size(), b.signals.size());
  double gap = 0.0;
  for (std::size_t i = 0; i < std::min(a.signals.size(), b.signals.size()); ++i)
    gap = std::max(gap, std::abs(a.signals.Column(column)[i] - b.signals.Column(column)[i]));
  return gap;
}

class PumpWithoutAccumulator : public testing::TestWithParam<const char*> {};
INSTANTIATE_TEST_SUITE_P(SupplyVolumes, PumpWithoutAccumulator,
                         testing::Values("", "supply_volume_m3 = 2e-5\n"));

TEST_P(PumpWithoutAccumulator, AutoAgreesWithATightDopri5Reference) {
  const Scenario tested = PumpedPress(GetParam());
  Scenario reference = tested;
  reference.solver.method = SolverMethod::kDopri5;
  reference.solver.relative_tolerance = 1e-9;
  reference.solver.absolute_tolerance_scale = 1e-3;
  reference.solver.max_steps *= 100;
  const SimulationResult r = Simulate(tested);
  const SimulationResult ref = Simulate(reference);
  // The stiff supply node needs a method that is stable at the sample period.
  EXPECT_EQ(r.solver.method, SolverMethod::kRosenbrock);
  EXPECT_GT(r.solver.stiffness_index, kStiffnessLimit);

  EXPECT_LT(MaxGap(r, ref, "position_m"), 2e-6);
  EXPECT_LT(MaxGap(r, ref, "supply_pressure_pa"), 1e3);
  // The relief opened: p_s rose past its cracking pressure (the plant's 10 MPa by default).
  double peak_supply_pa = 0.0;
  for (double p : ref.signals.Column("supply_pressure_pa"))
    peak_supply_pa = std::max(peak_supply_pa, p);
  EXPECT_GT(peak_supply_pa, 10.2e6);

  const auto dwell = PressDwell(tested);
  ASSERT_TRUE(dwell);
  const auto m = ComputeForceMetrics(r.signals, dwell);
  const auto m_ref = ComputeForceMetrics(ref.signals, dwell);
  ASSERT_TRUE(m && m_ref && m->press && m_ref->press && m->dwell && m_ref->dwell);
  EXPECT_EQ(m->press->outcome, PressOutcome::kHeld);
  EXPECT_EQ(m->press->outcome, m_ref->press->outcome);
  EXPECT_NEAR(m->press->from_s, m_ref->press->from_s, 1e-9);
  EXPECT_NEAR(m->press->peak_force_n, m_ref->press->peak_force_n, 1.0);
  EXPECT_NEAR(m->dwell->mean_external_force_n, m_ref->dwell->mean_external_force_n, 1.0);
  EXPECT_NEAR(m->max_cap_pressure_pa, m_ref->max_cap_pressure_pa, 1e3);
  EXPECT_NEAR(m->max_rod_pressure_pa, m_ref->max_rod_pressure_pa, 1e3);
}

}  // namespace
}  // namespace hydroservo
