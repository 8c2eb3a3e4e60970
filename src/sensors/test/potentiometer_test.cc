#include "sensors/potentiometer.h"

#include <cmath>

#include <gtest/gtest.h>

namespace hydroservo {
namespace {

TEST(Potentiometer, TenBitAdcResolvesTheStrokeIn1023Steps) {
  const Potentiometer pot({}, 0.1);
  std::mt19937_64 rng(1);
  EXPECT_NEAR(pot.resolution_m(), 0.2 / 1023, 1e-15);
  EXPECT_EQ(pot.Counts(0.0), 0);
  EXPECT_EQ(pot.Counts(5.0), 1023);
  EXPECT_EQ(pot.Counts(7.0), 1023);
  for (double x = -0.1; x <= 0.1; x += 0.00037)
    ASSERT_LE(std::abs(pot.Measure(x, rng) - x), 0.5 * pot.resolution_m() + 1e-15);
  EXPECT_EQ(pot.Measure(0.5, rng), 0.1);  // beyond the stroke the wiper stays at its end
}

TEST(Potentiometer, NoiseHasTheStatedSpreadAndIsSeeded) {
  PotentiometerOptions o;
  o.adc_bits = 0;
  o.noise_std_v = 0.01;
  const Potentiometer pot(o, 0.1);
  std::mt19937_64 rng(o.seed);
  double sum = 0, sum_sq = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const double e = pot.Measure(0.0, rng);
    sum += e;
    sum_sq += e * e;
  }
  const double std_m = std::sqrt(sum_sq / n - (sum / n) * (sum / n));
  EXPECT_NEAR(std_m, 0.01 / 25.0, 0.05 * 0.01 / 25.0);  // 25 V/m over the 0.2 m stroke
  std::mt19937_64 a(7), b(7);
  EXPECT_EQ(pot.Measure(0.01, a), pot.Measure(0.01, b));
}

TEST(Potentiometer, RejectsBadOptions) {
  PotentiometerOptions o;
  o.adc_bits = 40;
  EXPECT_THROW(Potentiometer(o, 0.1), std::invalid_argument);
  o = {};
  o.noise_std_v = -1;
  EXPECT_THROW(Potentiometer(o, 0.1), std::invalid_argument);
}

}  // namespace
}  // namespace hydroservo
