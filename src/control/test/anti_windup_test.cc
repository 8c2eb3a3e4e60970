#include "control/anti_windup.h"

#include <gtest/gtest.h>

namespace hydroservo {
namespace {

// Ki = 2000 V/(m s), limit 10 V, Tt = 0.02 s; e = 10 mm gives Ki e = 20 V/s.
LawOptions Pid(AntiWindup rule) {
  LawOptions o;
  o.ki_v_per_m_s = 2000.0;
  o.output_limit_v = 10.0;
  o.tracking_time_s = 0.02;
  o.anti_windup = rule;
  return o;
}

TEST(AntiWindup, ClampingHoldsTheIntegralOnlyWhileTheErrorPushesPastTheLimit) {
  const LawOptions o = Pid(AntiWindup::kClamping);
  EXPECT_EQ(IntegralRateVPerS(o, 0.01, 5.0), 20.0);     // inside the limits: Ki e
  EXPECT_EQ(IntegralRateVPerS(o, 0.01, 12.0), 0.0);     // above +10 V and e > 0: held
  EXPECT_EQ(IntegralRateVPerS(o, 0.01, 10.0), 0.0);     // at the limit itself: held
  EXPECT_EQ(IntegralRateVPerS(o, -0.01, 12.0), -20.0);  // e < 0 pulls it back in: integrates
  EXPECT_EQ(IntegralRateVPerS(o, -0.01, -12.0), 0.0);   // below -10 V and e < 0: held
  EXPECT_EQ(IntegralRateVPerS(o, 0.01, -12.0), 20.0);
}

TEST(AntiWindup, BackCalculationTracksTheSaturatedCommand) {
  const LawOptions o = Pid(AntiWindup::kBackCalculation);
  // 20 + (10 - 12) / 0.02 = 20 - 100 V/s; inside the limits no correction.
  EXPECT_DOUBLE_EQ(IntegralRateVPerS(o, 0.01, 12.0), -80.0);
  EXPECT_DOUBLE_EQ(IntegralRateVPerS(o, 0.01, -13.0), 20.0 + 3.0 / 0.02);
  EXPECT_EQ(IntegralRateVPerS(o, 0.01, 9.0), 20.0);
}

TEST(AntiWindup, NoneAlwaysIntegrates) {
  const LawOptions o = Pid(AntiWindup::kNone);
  EXPECT_EQ(IntegralRateVPerS(o, 0.01, 50.0), 20.0);
  EXPECT_EQ(IntegralRateVPerS(o, -0.005, -50.0), -10.0);
}

TEST(AntiWindup, TheSampledAndContinuousPidUseTheRule) {
  // Kp = 1000 V/m, Kd = 0: at e = 20 mm u = 20 V is past the limit, so clamping holds the
  // integral in both forms; at e = 5 mm (u = 5 V) the sampled one adds Ki e T = 10 V/s * 1 ms.
  LawOptions o = Pid(AntiWindup::kClamping);
  o.kd_v_s_per_m = 0.0;
  const LawInput saturated{0.02, 0.0, 0.0, 0.0, 0.0, 0.0};
  const LawInput inside{0.005, 0.0, 0.0, 0.0, 0.0, 0.0};
  LawState s;
  EXPECT_EQ(SampleLaw(o, nullptr, s, saturated, 1e-3), 10.0);
  EXPECT_EQ(s.integral_v, 0.0);
  EXPECT_EQ(PidIntegralRate(o, saturated, 0.0), 0.0);
  EXPECT_EQ(SampleLaw(o, nullptr, s, inside, 1e-3), 5.0);
  EXPECT_DOUBLE_EQ(s.integral_v, 10.0 * 1e-3);
  EXPECT_DOUBLE_EQ(PidIntegralRate(o, inside, 0.0), 10.0);
}

}  // namespace
}  // namespace hydroservo
