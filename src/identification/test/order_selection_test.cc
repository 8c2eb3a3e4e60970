// The order chosen by AIC on data from a known plant with noise: its own order, over the orders
// on either side.

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "identification/order_selection.h"
#include "linear/time_response.h"
#include "simulation/excitation.h"

namespace hydroservo {
namespace {

// 10 s at 1 kHz of plant driven by a 1-6 Hz multisine, white noise on the output of
// relative_sigma times its standard deviation.
IoRecord NoisyRecord(const TransferFunction& plant, double relative_sigma, std::uint64_t seed,
                     double phase_shift) {
  std::vector<double> lines;
  for (double hz = 1.0; hz <= 6.0 + 1e-9; hz += 0.5) lines.push_back(hz);
  MultisineShape shape = SchroederMultisine(lines, 1.0);
  for (Tone& t : shape.tones) t.phase_rad += phase_shift;
  const Reference u_of_t = Reference::Multisine(shape);
  IoRecord r;
  r.name = "synthetic";
  for (int k = 0; k <= 10000; ++k) {
    r.t_s.push_back(k * 1e-3);
    r.u.push_back(u_of_t.Value(k * 1e-3));
  }
  r.y = ForcedResponse(plant, r.u, 1e-3).y;
  double mean = 0.0, spread = 0.0;
  for (double v : r.y) mean += v;
  mean /= static_cast<double>(r.y.size());
  for (double v : r.y) spread += (v - mean) * (v - mean);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(
      0.0, relative_sigma * std::sqrt(spread / static_cast<double>(r.y.size())));
  for (double& v : r.y) v += noise(rng);
  return r;
}

TEST(SelectOrderByAic, ChoosesThePlantsOwnOrderAndReportsEachCandidate) {
  const TransferFunction plant(Polynomial({9272.0}), Polynomial({1.0, 205.5, 10560.0, 0.0}));
  // AIC takes one parameter too many with a probability of about 0.16 on any noise (chi-square
  // of one degree above 2): with this seed the fourth order's AIC is 1.7 above the third's.
  const IoRecord estimation = NoisyRecord(plant, 1e-3, 1, 0.0);
  const IoRecord validation = NoisyRecord(plant, 1e-3, 7, 1.0);
  IdentifyOptions o;
  o.structure = {4, 0, true};
  const OrderSelection s = SelectOrderByAic({estimation}, validation, o, 2, 4);
  ASSERT_EQ(s.candidates.size(), 3u);
  EXPECT_EQ(s.recommended, 1u);
  EXPECT_EQ(s.options.structure.den_order, 3);
  for (std::size_t i = 0; i < s.candidates.size(); ++i) {
    EXPECT_EQ(s.candidates[i].structure.den_order, static_cast<int>(i) + 2);
    ASSERT_TRUE(s.candidates[i].validation_fit_percent.has_value());
    if (i != s.recommended) {
      EXPECT_GT(s.candidates[i].aic, s.candidates[s.recommended].aic);
    }
  }
  // Order 2 cannot hold the third pole: a fit visibly worse than the true order's.
  EXPECT_LT(s.candidates[0].fit_percent, s.candidates[1].fit_percent - 0.5);
  // The recommended fit in full, its poles the plant's (-102.75 +- j 102.7 rad/s and 0).
  const std::vector<Complex> poles = s.result.model.Poles();
  ASSERT_EQ(poles.size(), 3u);
  const TransferFunction n = s.result.model.Normalized();
  EXPECT_NEAR(n.den().coefficient(2), 205.5, 205.5 * 1e-2);
  EXPECT_NEAR(n.den().coefficient(1), 10560.0, 10560.0 * 1e-2);
  EXPECT_NEAR(n.num().coefficient(0), 9272.0, 9272.0 * 1e-2);
}

TEST(SelectOrderByAic, RefusesARangeOutsideTheFit) {
  IdentifyOptions o;
  EXPECT_THROW(SelectOrderByAic({}, std::nullopt, o, 3, 2), std::invalid_argument);
  EXPECT_THROW(SelectOrderByAic({}, std::nullopt, o, 0, 2), std::invalid_argument);
  EXPECT_THROW(SelectOrderByAic({}, std::nullopt, o, 2, kMaxDenominatorOrder + 1),
               std::invalid_argument);
}

}  // namespace
}  // namespace hydroservo
