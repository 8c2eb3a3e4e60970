#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "linear/discretize.h"
#include "linear/pole_placement.h"
#include "linear/routh.h"
#include "model/linearize.h"

namespace hydroservo {
namespace {

int RhpCount(const Polynomial& p) {
  int n = 0;
  for (const Complex& r : p.Roots()) n += r.real() > 0;
  return n;
}

TEST(Routh, PdGainBoundaryOfThePapersLoop) {
  // Kd = 0.074: stable for 0 < Kp < 205.5 (10560 + 9272 Kd) / 9272.
  const double kd = 0.074;
  const auto range = PdStableKpRange(PaperEq11(), kd);
  ASSERT_TRUE(range.has_value());
  const double kp_max = 205.5 * (10560 + 9272 * kd) / 9272;
  EXPECT_NEAR(range->min, 0.0, 1e-12);
  EXPECT_NEAR(range->max, kp_max, 1e-12 * kp_max);
  for (double kp : {0.99 * kp_max, 1.01 * kp_max, 10.0}) {
    const Polynomial ch = Feedback(LoopTransfer({kp, 0.0, kd, 0.0}, PaperEq11())).den();
    const RouthTable t = Routh(ch);
    EXPECT_EQ(t.rhp_roots, RhpCount(ch)) << kp;
    EXPECT_EQ(t.stable, kp < kp_max) << kp;
  }
}

TEST(Routh, TextbookSpecialCases) {
  // s^4 + s^3 + 2 s^2 + 2 s + 3: a zero leading entry (epsilon), two right-half-plane roots.
  const Polynomial a({1, 1, 2, 2, 3});
  const RouthTable ta = Routh(a);
  EXPECT_EQ(ta.special_case, "epsilon");
  EXPECT_EQ(ta.rhp_roots, 2);
  EXPECT_EQ(RhpCount(a), 2);
  // s^5 + 2 s^4 + 24 s^3 + 48 s^2 - 25 s - 50 = (s^2 - 1)(s + 2)(s^2 + 25): a zero row.
  const Polynomial b({1, 2, 24, 48, -25, -50});
  const RouthTable tb = Routh(b);
  EXPECT_EQ(tb.special_case, "auxiliary");
  EXPECT_EQ(tb.rhp_roots, 1);
  EXPECT_FALSE(tb.stable);
  EXPECT_TRUE(Routh(Polynomial({1, 6, 11, 6})).stable);
}

// The table printed is the polynomial's own, though it is computed on p(2^e s).
TEST(Routh, RowsAreThePolynomialsOwnWhateverTheBalancingScale) {
  const RouthTable t = Routh(Polynomial({1, 6, 11, 6}));
  const std::vector<std::vector<double>> want{{1, 11}, {6, 6}, {10, 0}, {6, 0}};
  ASSERT_EQ(t.rows.size(), want.size());
  for (std::size_t r = 0; r < want.size(); ++r)
    for (std::size_t j = 0; j < want[r].size(); ++j)
      EXPECT_NEAR(t.rows[r][j], want[r][j], 1e-13 * 11) << r << "," << j;
  // The auxiliary row: d/ds (2 s^4 + 48 s^2 - 50) = 8 s^3 + 96 s.
  const RouthTable b = Routh(Polynomial({1, 2, 24, 48, -25, -50}));
  EXPECT_NEAR(b.rows[2][0], 8.0, 1e-12);
  EXPECT_NEAR(b.rows[2][1], 96.0, 1e-12);
  EXPECT_NEAR(b.rows[3][0], 24.0, 1e-12);
  EXPECT_NEAR(b.rows[3][1], -50.0, 1e-12);
}

// Issue 25.4: s^3 + s^2 + 1e14 s + 1e13 (poles -0.1 and -0.45 +- 1e7j) was "not stable
// (epsilon case)": a real entry was taken for zero relative to the largest coefficient.
TEST(Routh, CoefficientsSpanningManyDecadesAreNotTakenForZero) {
  const RouthTable t = Routh(Polynomial({1, 1, 1e14, 1e13}));
  EXPECT_EQ(t.special_case, "");
  EXPECT_TRUE(t.stable);
  EXPECT_EQ(t.rhp_roots, 0);
}

// From a new-user trial: s^4 + 100 s^3 + 1e4 s^2 + 1e6 s + 1 (a loop with poles near
// 2.5e-7 +- 100j) is an epsilon case whose limit eps -> 0+ counts 2 right-half-plane roots; an
// epsilon of 1e-9 of the largest entry (1e-3) made it 0.
TEST(Routh, TheEpsilonCaseTakesTheLimitOfASmallEpsilon) {
  const Polynomial p({1, 100, 1e4, 1e6, 1});
  const RouthTable t = Routh(p);
  EXPECT_EQ(t.special_case, "epsilon");
  EXPECT_EQ(RhpCount(p), 2);
  EXPECT_EQ(t.rhp_roots, 2);
  EXPECT_FALSE(t.stable);
}

// The verdict against the roots on random polynomials made from their roots: magnitudes over 10
// decades and a leading coefficient over 10 more, so coefficients span 20 decades and more;
// no root within 0.6 degrees of the imaginary axis, where the roots' own real parts are noise.
TEST(Routh, CountsTheRightHalfPlaneRootsOfRandomPolynomialsSpanningTwentyDecades) {
  std::mt19937_64 rng(25004);
  std::uniform_real_distribution<double> decade(-3.0, 7.0), leading(-5.0, 5.0), unit(0.0, 1.0),
      angle(0.01, 1.5607);
  std::uniform_int_distribution<int> degree(1, 7);
  int special = 0;
  for (int trial = 0; trial < 5000; ++trial) {
    const int n = degree(rng);
    std::vector<Complex> roots;
    int rhp = 0;
    while (static_cast<int>(roots.size()) < n) {
      const double mag = std::pow(10.0, decade(rng)), sign = unit(rng) < 0.3 ? 1.0 : -1.0;
      if (n - static_cast<int>(roots.size()) >= 2 && unit(rng) < 0.5) {
        const double a = angle(rng);
        roots.push_back({sign * mag * std::sin(a), mag * std::cos(a)});
        roots.push_back({sign * mag * std::sin(a), -mag * std::cos(a)});
        rhp += sign > 0 ? 2 : 0;
      } else {
        roots.push_back({sign * mag, 0.0});
        rhp += sign > 0;
      }
    }
    const Polynomial p = Polynomial::FromRoots(roots, std::pow(10.0, leading(rng)));
    const RouthTable t = Routh(p);
    special += !t.special_case.empty();
    EXPECT_EQ(t.rhp_roots, rhp) << "trial " << trial << ": "
                                << ::testing::PrintToString(p.coefficients());
    EXPECT_EQ(t.stable, rhp == 0) << "trial " << trial << ": "
                                  << ::testing::PrintToString(p.coefficients());
  }
  EXPECT_EQ(special, 0);
}

void ExpectCoefficients(const Polynomial& got, const std::vector<double>& want, double rel) {
  ASSERT_EQ(got.coefficients().size(), want.size());
  double scale = 0.0;
  for (double w : want) scale = std::max(scale, std::abs(w));
  for (std::size_t i = 0; i < want.size(); ++i)
    EXPECT_NEAR(got.coefficients()[i], want[i], rel * scale) << i;
}

// GNU Octave control 3.4.0: c2d(tf(9272, [1 205.5 10560 0]), 0.001, method).
TEST(C2d, ThirdOrderPlantWithIntegratorMatchesGnuOctave) {
  const TransferFunction g = PaperEq11();
  const double ts = 1e-3;
  const std::vector<double> den{1, -2.804702867353556, 2.618942961920711, -0.8142400945671547};
  const TransferFunction zoh = C2d(g, ts, DiscretizationMethod::kZoh).Normalized();
  ExpectCoefficients(zoh.num(),
                     {1.468334031388695e-06, 5.580685541437981e-06, 1.32495492759825e-06}, 1e-9);
  ExpectCoefficients(zoh.den(), den, 1e-12);
  const TransferFunction foh = C2d(g, ts, DiscretizationMethod::kFoh).Normalized();
  ExpectCoefficients(
      foh.num(),
      {3.708550213109841e-07, 3.916491835472875e-06, 3.758792119549138e-06, 3.278355240919451e-07},
      1e-9);
  ExpectCoefficients(foh.den(), den, 1e-12);
  const TransferFunction tustin = C2d(g, ts, DiscretizationMethod::kTustin).Normalized();
  ExpectCoefficients(
      tustin.num(),
      {1.04849871990881e-06, 3.145496159726433e-06, 3.145496159726435e-06, 1.04849871990881e-06},
      1e-12);
  ExpectCoefficients(tustin.den(), {1, -2.804539574267906, 2.618632337907888, -0.8140927636399825},
                     1e-12);
  const TransferFunction prewarp = C2d(g, ts, DiscretizationMethod::kTustin, 100.0).Normalized();
  ExpectCoefficients(
      prewarp.num(),
      {1.051039093972874e-06, 3.153117281918625e-06, 3.153117281918618e-06, 1.051039093972875e-06},
      1e-12);
  ExpectCoefficients(prewarp.den(), {1, -2.804384499483069, 2.618337352845721, -0.8139528533626516},
                     1e-12);
  const TransferFunction matched = C2d(g, ts, DiscretizationMethod::kMatched).Normalized();
  ExpectCoefficients(matched.num(),
                     {2.201847262049849e-06, 4.403694524099697e-06, 2.201847262049849e-06}, 1e-9);
  ExpectCoefficients(matched.den(), den, 1e-12);
}

TEST(C2d, BackwardEulerMapsPolesByOneOverOneMinusST) {
  const TransferFunction g(Polynomial({3.0}), Polynomial({1.0, 3.0}));
  const TransferFunction d = C2d(g, 0.1, DiscretizationMethod::kBackwardEuler);
  ASSERT_EQ(d.Poles().size(), 1u);
  EXPECT_NEAR(d.Poles()[0].real(), 1.0 / (1.0 + 3.0 * 0.1), 1e-14);
  EXPECT_NEAR(d.DcGain(), 1.0, 1e-14);
}

TEST(D2c, UndoesTheZeroOrderHold) {
  const TransferFunction g(Polynomial({4.0, 8.0}), Polynomial({1.0, 3.0, 2.0}));
  const TransferFunction back = D2cZoh(C2d(g, 0.05, DiscretizationMethod::kZoh)).Normalized();
  ExpectCoefficients(back.num(), {4.0, 8.0}, 1e-9);
  ExpectCoefficients(back.den(), {1.0, 3.0, 2.0}, 1e-9);
  EXPECT_THROW(D2cZoh(TransferFunction(Polynomial({1.0}), Polynomial({1.0, 0.5}), 0.1)),
               std::invalid_argument);  // a pole at z = -0.5 has no real logarithm
}

}  // namespace
}  // namespace hydroservo
