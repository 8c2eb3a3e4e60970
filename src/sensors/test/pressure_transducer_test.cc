#include "sensors/pressure_transducer.h"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

namespace hydroservo {
namespace {

constexpr double kSupplyPa = 10e6;

TEST(PressureTransducer, TwelveBitsOverTheSupplyResolve4095Steps) {
  const PressureTransducer t({}, kSupplyPa);  // 0 .. supply, 12 bits
  EXPECT_DOUBLE_EQ(t.resolution_pa(), kSupplyPa / 4095.0);
  EXPECT_EQ(t.Counts(0.0), 0);
  EXPECT_EQ(t.Counts(kSupplyPa), 4095);
  EXPECT_EQ(t.Counts(0.49 * t.resolution_pa()), 0);
  EXPECT_EQ(t.Counts(0.51 * t.resolution_pa()), 1);
  std::mt19937_64 rng(1);
  // Every reading is a level of the ADC and within half a step of the truth.
  for (double p = 0.0; p <= kSupplyPa; p += 1234.5) {
    const double m = t.Measure(p, rng);
    ASSERT_LE(std::abs(m - p), 0.5 * t.resolution_pa() * (1 + 1e-12)) << p;
    const double level = m / t.resolution_pa();
    ASSERT_NEAR(level, std::round(level), 1e-9) << p;
  }
  EXPECT_EQ(t.Measure(0.0, rng), 0.0);  // both ends are exact levels
  EXPECT_DOUBLE_EQ(t.Measure(kSupplyPa, rng), kSupplyPa);
}

TEST(PressureTransducer, AnOffsetRangeQuantizesFromItsMinimum) {
  PressureTransducerOptions o;
  o.min_pressure_pa = -1e5;
  o.max_pressure_pa = 25e6;
  o.adc_bits = 10;
  const PressureTransducer t(o, kSupplyPa);
  const double step = (25e6 + 1e5) / 1023.0;
  EXPECT_DOUBLE_EQ(t.resolution_pa(), step);
  std::mt19937_64 rng(1);
  // 5 MPa lies 5.1e6 / step = 207.85... steps above the minimum: count 208.
  EXPECT_EQ(t.Counts(5e6), 208);
  EXPECT_DOUBLE_EQ(t.Measure(5e6, rng), -1e5 + 208 * step);
}

TEST(PressureTransducer, ClampsToItsRange) {
  PressureTransducerOptions o;
  o.max_pressure_pa = 16e6;
  const PressureTransducer t(o, kSupplyPa);
  std::mt19937_64 rng(1);
  EXPECT_EQ(t.Measure(-3e5, rng), 0.0);  // below the range: the minimum
  EXPECT_DOUBLE_EQ(t.Measure(40e6, rng), 16e6);
  EXPECT_EQ(t.Counts(-1.0), 0);
  EXPECT_EQ(t.Counts(1e9), 4095);
  o.adc_bits = 0;
  const PressureTransducer analog(o, kSupplyPa);
  EXPECT_EQ(analog.Measure(-3e5, rng), 0.0);
  EXPECT_EQ(analog.Measure(40e6, rng), 16e6);
  EXPECT_EQ(analog.Measure(1234.5, rng), 1234.5);  // inside the range: the pressure itself
}

// Sample mean and standard deviation of n readings of the same pressure.
struct Moments {
  double mean, std;
};
Moments Sampled(const PressureTransducer& t, double p, std::mt19937_64& rng, int n) {
  double sum = 0.0, sum_sq = 0.0;
  for (int i = 0; i < n; ++i) {
    const double e = t.Measure(p, rng) - p;
    sum += e;
    sum_sq += e * e;
  }
  const double mean = sum / n;
  return {p + mean, std::sqrt(sum_sq / n - mean * mean)};
}

TEST(PressureTransducer, NoiseHasTheSetMeanAndSpread) {
  constexpr int kN = 40000;
  PressureTransducerOptions o;
  o.adc_bits = 0;
  o.noise_std_pa = 2e4;
  std::mt19937_64 rng = TransducerNoise(o.seed, 0);
  const Moments analog = Sampled(PressureTransducer(o, kSupplyPa), 4e6, rng, kN);
  // The sample mean's own spread is sigma / sqrt(n) = 100 Pa; the sample std's ~0.35 %.
  EXPECT_NEAR(analog.mean, 4e6, 4.0 * o.noise_std_pa / std::sqrt(kN));
  EXPECT_NEAR(analog.std, o.noise_std_pa, 0.02 * o.noise_std_pa);
  // Behind the 12-bit ADC (step 2442 Pa, below the noise) the quantization error adds its
  // uniform variance step^2 / 12 and the mean stays unbiased.
  o.adc_bits = 12;
  const PressureTransducer quantized(o, kSupplyPa);
  const Moments q = Sampled(quantized, 4e6 + 0.3 * quantized.resolution_pa(), rng, kN);
  const double expected_std =
      std::sqrt(o.noise_std_pa * o.noise_std_pa +
                quantized.resolution_pa() * quantized.resolution_pa() / 12.0);
  EXPECT_NEAR(q.mean, 4e6 + 0.3 * quantized.resolution_pa(), 4.0 * expected_std / std::sqrt(kN));
  EXPECT_NEAR(q.std, expected_std, 0.02 * expected_std);
}

TEST(PressureTransducer, TheSameSeedGivesTheSameReadingsAndChannelsDiffer) {
  PressureTransducerOptions o;
  o.noise_std_pa = 5e4;
  o.seed = 42;
  const PressureTransducer t(o, kSupplyPa);
  std::mt19937_64 a = TransducerNoise(o.seed, 0), b = TransducerNoise(o.seed, 0);
  std::mt19937_64 rod = TransducerNoise(o.seed, 1), other = TransducerNoise(43, 0);
  int rod_differs = 0, seed_differs = 0;
  for (int i = 0; i < 100; ++i) {
    const double ra = t.Measure(3e6, a);
    ASSERT_EQ(ra, t.Measure(3e6, b));
    rod_differs += ra != t.Measure(3e6, rod);
    seed_differs += ra != t.Measure(3e6, other);
  }
  // Independent streams: two readings of sigma = 20 steps agree in about 1 of 70 draws.
  EXPECT_GT(rod_differs, 90);
  EXPECT_GT(seed_differs, 90);
}

TEST(PressureTransducer, ValidationNamesTheKeyAndRule) {
  const auto message = [](const PressureTransducerOptions& o) -> std::string {
    try {
      o.Validate(kSupplyPa);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  PressureTransducerOptions o;
  o.adc_bits = 25;
  EXPECT_EQ(message(o), "pressure_sensors adc_bits = 25 must be in [0, 24] (0: no quantization)");
  o = {};
  o.noise_std_pa = -1.0;
  EXPECT_EQ(message(o), "pressure_sensors noise_std_pa = -1 must be >= 0");
  o = {};
  o.min_pressure_pa = 12e6;
  EXPECT_EQ(message(o),
            "pressure_sensors max_pressure_pa = 1e+07 (the plant's supply_pressure_pa, as it is "
            "unset) must be finite and above min_pressure_pa = 1.2e+07");
  o.max_pressure_pa = 20e6;
  EXPECT_EQ(message(o), "");
  o.adc_bits = -1;
  EXPECT_THROW(PressureTransducer(o, kSupplyPa), std::invalid_argument);
}

}  // namespace
}  // namespace hydroservo
