// Discrete-time ARX and output-error fits, against data made by known difference equations and
// by the zero-order-hold sampling of a known continuous plant.

#include "identification/discrete_fit.h"

#include <cmath>
#include <random>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "identification/tf_fit.h"

namespace hydroservo {
namespace {

using ::testing::HasSubstr;

// Held random levels every 20 samples (a PRBS-like test signal), 1 kHz, 3 s.
IoRecord RandomSteps() {
  IoRecord r;
  r.name = "prbs.csv";
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> level(-1.0, 1.0);
  double u = 0.0;
  for (int k = 0; k < 3000; ++k) {
    if (k % 20 == 0) u = level(rng);
    r.t_s.push_back(k * 1e-3);
    r.u.push_back(u);
  }
  return r;
}

// y[k] = 1.5 y[k-1] - 0.7 y[k-2] + u[k-1] + 0.5 u[k-2]: A = 1 - 1.5 q^-1 + 0.7 q^-2.
std::vector<double> KnownSystem(const std::vector<double>& u) {
  std::vector<double> y(u.size(), 0.0);
  const auto at = [](const std::vector<double>& s, std::size_t k, std::size_t lag) {
    return k >= lag ? s[k - lag] : 0.0;  // from rest
  };
  for (std::size_t k = 0; k < u.size(); ++k)
    y[k] = 1.5 * at(y, k, 1) - 0.7 * at(y, k, 2) + at(u, k, 1) + 0.5 * at(u, k, 2);
  return y;
}

TEST(DiscreteFit, ArxOfANoiseFreeDifferenceEquationIsExact) {
  IoRecord r = RandomSteps();
  r.y = KnownSystem(r.u);
  const DiscreteFit fit = FitDiscrete({r}, DiscreteModel::kArx, {2, 2, 1});
  // z^2 - 1.5 z + 0.7 over z + 0.5.
  const auto den = fit.model.den().coefficients(), num = fit.model.num().coefficients();
  ASSERT_EQ(den.size(), 3u);
  EXPECT_NEAR(den[1], -1.5, 1e-10);
  EXPECT_NEAR(den[2], 0.7, 1e-10);
  EXPECT_NEAR(num[num.size() - 2], 1.0, 1e-10);
  EXPECT_NEAR(num.back(), 0.5, 1e-10);
  EXPECT_DOUBLE_EQ(fit.model.sample_time_s(), 1e-3);
  EXPECT_GT(fit.fit_percent[0], 99.9999);
}

// Output noise makes ARX's equation error coloured, so ARX is biased; the output-error fit is
// not: its poles come back to 1e-2, ARX's visibly off.
TEST(DiscreteFit, OutputErrorRemovesTheBiasOfArxUnderOutputNoise) {
  IoRecord r = RandomSteps();
  r.y = KnownSystem(r.u);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, 0.3);  // about 5 % of the output's spread
  for (double& v : r.y) v += noise(rng);
  const DiscreteFit oe = FitDiscrete({r}, DiscreteModel::kOutputError, {2, 2, 1});
  const DiscreteFit arx = FitDiscrete({r}, DiscreteModel::kArx, {2, 2, 1});
  const auto d_oe = oe.model.den().coefficients(), d_arx = arx.model.den().coefficients();
  EXPECT_NEAR(d_oe[1], -1.5, 1e-2);
  EXPECT_NEAR(d_oe[2], 0.7, 1e-2);
  EXPECT_GT(std::abs(d_arx[1] + 1.5) + std::abs(d_arx[2] - 0.7),
            3 * (std::abs(d_oe[1] + 1.5) + std::abs(d_oe[2] - 0.7)));
}

// Levenberg-Marquardt's end is carried: converged from ARX's start by default, its evaluation
// limit when that allows one evaluation per parameter, and nothing for ARX (solved directly).
TEST(DiscreteFit, TheOutputErrorFitSaysHowItEnded) {
  IoRecord r = RandomSteps();
  r.y = KnownSystem(r.u);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, 0.3);
  for (double& v : r.y) v += noise(rng);
  const DiscreteFit converged = FitDiscrete({r}, DiscreteModel::kOutputError, {2, 2, 1});
  ASSERT_TRUE(converged.status.has_value());
  EXPECT_TRUE(Converged(*converged.status)) << ToString(*converged.status);
  const DiscreteFit stopped = FitDiscrete({r}, DiscreteModel::kOutputError, {2, 2, 1}, 1);
  ASSERT_TRUE(stopped.status.has_value());
  EXPECT_EQ(*stopped.status, FitStatus::kEvaluationLimit);
  EXPECT_FALSE(Converged(*stopped.status));
  // Stopped early, it is still on ARX's biased side of the converged fit.
  const auto d_stop = stopped.model.den().coefficients(),
             d_oe = converged.model.den().coefficients();
  EXPECT_GT(std::abs(d_stop[1] + 1.5) + std::abs(d_stop[2] - 0.7),
            std::abs(d_oe[1] + 1.5) + std::abs(d_oe[2] - 0.7));
  EXPECT_FALSE(FitDiscrete({r}, DiscreteModel::kArx, {2, 2, 1}).status.has_value());
  EXPECT_THROW(FitDiscrete({r}, DiscreteModel::kOutputError, {2, 2, 1}, 0), std::invalid_argument);
}

// A continuous plant sampled with a hold is exactly an ARX model of (2, 2, 1): the fit and its
// continuous equivalent give the plant back (our c2d and d2c on either side of the fit).
TEST(DiscreteFit, TheContinuousEquivalentOfASampledPlantIsThePlant) {
  const TransferFunction g(Polynomial({4000.0}), Polynomial({1.0, 60.0, 4000.0}));
  IoRecord r = RandomSteps();
  r.y = SimulateRecord(g, r);
  const DiscreteFit fit = FitDiscrete({r}, DiscreteModel::kArx, {2, 2, 1});
  ASSERT_TRUE(fit.continuous.has_value()) << fit.no_continuous_because;
  for (double w : {1.0, 30.0, 63.0, 200.0, 1000.0}) {
    const Complex want = g.FrequencyResponse(w), got = fit.continuous->FrequencyResponse(w);
    EXPECT_LT(std::abs(got - want), 1e-6 * std::abs(want)) << w;
  }
}

TEST(DiscreteFit, BadOrdersAndShortRecordsAreRefused) {
  IoRecord r = RandomSteps();
  r.y = KnownSystem(r.u);
  EXPECT_THAT(
      [&] {
        FitDiscrete({r}, DiscreteModel::kArx, {0, 2, 1});
      },
      ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("--na 0")));
  r.t_s.resize(30), r.u.resize(30), r.y.resize(30);
  EXPECT_THAT(
      [&] {
        FitDiscrete({r}, DiscreteModel::kArx, {2, 2, 1});
      },
      ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("too few")));
  EXPECT_THAT([] { ParseDiscreteModel("armax"); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("allowed: arx, oe")));
}

}  // namespace
}  // namespace hydroservo
