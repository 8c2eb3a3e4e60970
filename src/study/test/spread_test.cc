// The spread shapes against their definitions: the moments of many draws against the closed
// forms, the bounds each shape promises, and the normal draws of today bit for bit.

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "study/spread.h"

namespace hydroservo {
namespace {

constexpr int kDraws = 200000;

std::vector<double> Draws(SpreadShape shape, double relative, double nominal) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal(0.0, 1.0);
  const Spread s{"plant.mass_kg", relative, shape};
  std::vector<double> out;
  for (int i = 0; i < kDraws; ++i) out.push_back(Draw(s, nominal, rng, normal));
  return out;
}

double Mean(const std::vector<double>& v) {
  double sum = 0.0;
  for (double x : v) sum += x;
  return sum / static_cast<double>(v.size());
}

double StandardDeviation(const std::vector<double>& v) {
  const double m = Mean(v);
  double sum = 0.0;
  for (double x : v) sum += (x - m) * (x - m);
  return std::sqrt(sum / static_cast<double>(v.size() - 1));
}

TEST(Spread, NormalDrawsAreTodaysFormulaBitForBit) {
  std::mt19937_64 a(11), b(11);
  std::normal_distribution<double> na(0.0, 1.0), nb(0.0, 1.0);
  const Spread s{"plant.mass_kg", 0.2, SpreadShape::kNormal};
  for (int i = 0; i < 1000; ++i) EXPECT_EQ(Draw(s, 9.19, a, na), 9.19 * (1.0 + 0.2 * nb(b)));
}

// Mean and standard deviation within 4 standard errors of the closed forms: the normal and the
// lognormal keep the nominal as the mean and r times it as the deviation; the uniform's is
// r / sqrt(3); the truncated normal's is r sqrt(1 - 2 c phi(c) / (2 Phi(c) - 1)), c = 3.
TEST(Spread, EachShapeHasTheMomentsOfItsDefinition) {
  const double nominal = 1.4e9, r = 0.3, pi = std::acos(-1.0);
  const double c = kTruncationSigmas, phi = std::exp(-0.5 * c * c) / std::sqrt(2.0 * pi);
  const double truncated = r * std::sqrt(1.0 - 2.0 * c * phi / std::erf(c / std::sqrt(2.0)));
  const struct {
    SpreadShape shape;
    double relative_std;
  } cases[] = {{SpreadShape::kNormal, r},
               {SpreadShape::kTruncatedNormal, truncated},
               {SpreadShape::kUniform, r / std::sqrt(3.0)},
               {SpreadShape::kLognormal, r}};
  for (const auto& k : cases) {
    const std::vector<double> v = Draws(k.shape, r, nominal);
    const double standard_error = k.relative_std * nominal / std::sqrt(double(kDraws));
    EXPECT_NEAR(Mean(v), nominal, 4.0 * standard_error) << ToString(k.shape);
    // The deviation's standard error is about sigma / sqrt(2 n); the lognormal's tail is
    // heavier: 4 times that.
    EXPECT_NEAR(StandardDeviation(v), k.relative_std * nominal,
                16.0 * k.relative_std * nominal / std::sqrt(2.0 * kDraws))
        << ToString(k.shape);
  }
}

TEST(Spread, EachShapeStaysWithinItsBounds) {
  const double nominal = -2.0;  // a negative nominal value keeps its sign under lognormal
  const auto lognormal = Draws(SpreadShape::kLognormal, 0.9, nominal);
  EXPECT_LT(*std::max_element(lognormal.begin(), lognormal.end()), 0.0);
  const auto uniform = Draws(SpreadShape::kUniform, 0.1, nominal);
  EXPECT_GE(*std::min_element(uniform.begin(), uniform.end()), nominal * 1.1);
  EXPECT_LE(*std::max_element(uniform.begin(), uniform.end()), nominal * 0.9);
  const auto truncated = Draws(SpreadShape::kTruncatedNormal, 0.1, nominal);
  EXPECT_GE(*std::min_element(truncated.begin(), truncated.end()), nominal * 1.3);
  EXPECT_LE(*std::max_element(truncated.begin(), truncated.end()), nominal * 0.7);
  // The plain normal does reach beyond 3 sigma in 200,000 draws (0.27 % of them).
  const auto normal = Draws(SpreadShape::kNormal, 0.1, nominal);
  EXPECT_LT(*std::min_element(normal.begin(), normal.end()), nominal * 1.3);
}

TEST(Spread, ShapesAreParsedByTheirNamesAndAnUnknownOneIsRefused) {
  for (SpreadShape s : {SpreadShape::kNormal, SpreadShape::kTruncatedNormal, SpreadShape::kUniform,
                        SpreadShape::kLognormal})
    EXPECT_EQ(ParseSpreadShape("--spread k", ToString(s)), s);
  try {
    ParseSpreadShape("--spread plant.mass_kg", "gauss");
    ADD_FAILURE() << "gauss was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("--spread plant.mass_kg: unknown spread shape "
                                               "\"gauss\"; allowed: normal, truncated_normal"));
  }
}

}  // namespace
}  // namespace hydroservo
