#include "simulation/force_metrics.h"

#include <array>
#include <cmath>

#include <gtest/gtest.h>

namespace hydroservo {
namespace {

// A made-up press record on a 10 ms grid: the piston force ramps 0 -> 5100 N over 1 s and holds;
// the workpiece sees 20 N less. With a 5000 N setpoint and a 50 N band the dwell starts where the
// ramp passes 4950 N, t = 4950 / 5100 s rounded up to the grid (0.98 s), and its mean and worst
// error follow from the ramp by hand.
SignalLog PressRecord() {
  SignalLog log(
      {"t_s", "cap_pressure_pa", "rod_pressure_pa", "piston_force_n", "external_force_n"});
  for (int k = 0; k <= 200; ++k) {
    const double t = 0.01 * k;
    const double f = 5100.0 * std::min(t, 1.0);
    const std::array<double, 5> row{t, 1e6 + 4e6 * std::min(t, 1.0), 3e6 - 1e6 * std::sin(t), f,
                                    f - 20.0};
    log.Append(row);
  }
  return log;
}

TEST(ForceMetrics, PeaksOfAPressRecord) {
  const auto m = ComputeForceMetrics(PressRecord(), std::nullopt);
  ASSERT_TRUE(m.has_value());
  EXPECT_DOUBLE_EQ(m->max_cap_pressure_pa, 5e6);
  EXPECT_DOUBLE_EQ(m->max_rod_pressure_pa, 3e6);  // sin(t) >= 0 on [0, 2]: the largest at t = 0
  EXPECT_DOUBLE_EQ(m->min_chamber_pressure_pa, 1e6);
  EXPECT_DOUBLE_EQ(m->max_abs_piston_force_n, 5100.0);
  EXPECT_FALSE(m->dwell.has_value());
}

TEST(ForceMetrics, TheDwellStartsInTheBandAndAveragesOverItsLength) {
  const auto m = ComputeForceMetrics(PressRecord(), DwellWindow{5000.0, 50.0, 0.5});
  ASSERT_TRUE(m.has_value() && m->dwell.has_value());
  const DwellMetrics& d = *m->dwell;
  EXPECT_NEAR(d.start_s, 0.98, 1e-12);
  EXPECT_NEAR(d.covered_s, 0.5, 1e-12);
  // Samples 0.98, 0.99 on the ramp (4998, 5049), then 49 at 5100: 51 samples.
  const double piston_mean = (4998.0 + 5049.0 + 49 * 5100.0) / 51;
  EXPECT_NEAR(d.mean_piston_force_n, piston_mean, 1e-9);
  EXPECT_NEAR(d.mean_external_force_n, piston_mean - 20.0, 1e-9);
  EXPECT_NEAR(d.max_external_force_error_n, 80.0, 1e-9);  // 5100 - 20 - 5000
}

TEST(ForceMetrics, NoDwellWhenTheForceNeverReachesTheBand) {
  const auto m = ComputeForceMetrics(PressRecord(), DwellWindow{8000.0, 50.0, 0.5});
  ASSERT_TRUE(m.has_value());
  EXPECT_FALSE(m->dwell.has_value());
}

TEST(ForceMetrics, NoneForAPlantWithoutChambers) {
  SignalLog log({"t_s", "position_m", "load_pressure_pa"});
  log.Append(std::array<double, 3>{0.0, 0.0, 0.0});
  EXPECT_FALSE(ComputeForceMetrics(log, DwellWindow{5000.0, 50.0, 0.5}).has_value());
}

}  // namespace
}  // namespace hydroservo
