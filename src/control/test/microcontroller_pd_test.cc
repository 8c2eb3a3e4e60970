#include "control/microcontroller_pd.h"

#include <cmath>

#include <gtest/gtest.h>

#include "control/continuous_pd.h"

namespace hydroservo {
namespace {

TEST(MicrocontrollerPd, DelayLineShiftsTheCommandByWholeSamples) {
  MicrocontrollerPdOptions o;
  o.delay_samples = 2;
  o.dac_bits = 0;
  o.kd_v_s_per_m = 0.0;
  MicrocontrollerPdState s = MakeMicrocontrollerPdState(o);
  // Errors 1, 2, 3, 4 mm give 1, 2, 3, 4 V, each applied two samples later.
  const double expected[] = {0.0, 0.0, 1.0, 2.0};
  for (int k = 0; k < 4; ++k)
    EXPECT_NEAR(MicrocontrollerPdSample(o, s, 1e-3 * (k + 1), 0.0), expected[k], 1e-12);
}

TEST(MicrocontrollerPd, FilteredDifferenceConvergesToTheSlopeOfARamp) {
  MicrocontrollerPdOptions o;
  o.delay_samples = 0;
  o.dac_bits = 0;
  o.kp_v_per_m = 0.0;
  o.kd_v_s_per_m = 1.0;
  o.output_limit_v = 100.0;
  MicrocontrollerPdState s = MakeMicrocontrollerPdState(o);
  double u = 0.0;
  // Position ramp at 0.05 m/s; after many filter time constants u = -Kd v.
  for (int k = 0; k < 200; ++k)
    u = MicrocontrollerPdSample(o, s, 0.0, 0.05 * k * o.sample_period_s);
  EXPECT_NEAR(u, -0.05, 1e-12);
  // One time constant after a velocity step the filter has covered 1 - 1/e of it.
  MicrocontrollerPdState fresh = MakeMicrocontrollerPdState(o);
  const int n = 5;  // tau / T
  for (int k = 0; k <= n + 1; ++k) u = MicrocontrollerPdSample(o, fresh, 0.0, 0.05 * k * 1e-3);
  EXPECT_NEAR(-u / 0.05, 1.0 - std::exp(-1.0 - 1e-3 / 0.005), 1e-9);
}

TEST(MicrocontrollerPd, PwmLevelsIncludeZeroAndTheLimits) {
  MicrocontrollerPdOptions o;  // 10 bits: 1023 steps of 10 V / 1023 per direction
  const double step = 10.0 / 1023.0;
  EXPECT_EQ(QuantizeCommand(o, 0.0), 0.0);
  EXPECT_EQ(QuantizeCommand(o, 25.0), 10.0);
  EXPECT_EQ(QuantizeCommand(o, -25.0), -10.0);
  EXPECT_NEAR(QuantizeCommand(o, 0.6 * step), step, 1e-15);
  EXPECT_EQ(QuantizeCommand(o, 0.4 * step), 0.0);
  for (double u = -10; u <= 10; u += 0.0123)
    EXPECT_LE(std::abs(QuantizeCommand(o, u) - u), 0.5 * step + 1e-12);
}

TEST(MicrocontrollerPd, ValidationNamesTheField) {
  MicrocontrollerPdOptions o;
  o.sample_period_s = 0.0;
  EXPECT_THROW(o.Validate(), std::invalid_argument);
  o = {};
  o.kd_v_s_per_m = -1;
  EXPECT_THROW(o.Validate(), std::invalid_argument);
  ContinuousPdOptions c;
  c.output_limit_v = 0;
  EXPECT_THROW(c.Validate(), std::invalid_argument);
}

TEST(ContinuousPd, SaturatesAndActsOnTheMeasuredVelocity) {
  const ContinuousPdOptions o;
  EXPECT_EQ(ContinuousPdCommand(o, 0.039, 0.0, 0.0), 10.0);
  EXPECT_NEAR(ContinuousPdCommand(o, 0.001, 0.0, 0.05), 1.0 - 7.4 * 0.05, 1e-12);
}

}  // namespace
}  // namespace hydroservo
