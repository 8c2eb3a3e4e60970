#include "linear/frequency_response.h"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "linear/pole_placement.h"
#include "model/linearize.h"

namespace hydroservo {
namespace {

// Independent crossings: |L(jw)| = 1 is the real polynomial N(jw)N(-jw) - D(jw)D(-jw) = 0 and
// Im L(jw) = 0 is Im(N(jw) D(-jw)) = 0, solved as polynomials in w.
Polynomial AtJw(const Polynomial& p, bool real_part) {
  // p(jw) = sum c_k j^k w^k: keep the real (k even) or imaginary (k odd) terms as a polynomial in
  // w.
  std::vector<double> c(static_cast<std::size_t>(p.degree()) + 1, 0.0);
  for (int k = 0; k <= p.degree(); ++k) {
    const bool even = k % 2 == 0;
    if (even != real_part) continue;
    const double sign = (k % 4 == 0 || k % 4 == 1) ? 1.0 : -1.0;
    c[static_cast<std::size_t>(p.degree() - k)] = sign * p.coefficient(k);
  }
  return Polynomial(c);
}

std::vector<double> PositiveRealRoots(const Polynomial& p) {
  std::vector<double> w;
  for (const Complex& r : p.Roots())
    if (std::abs(r.imag()) < 1e-7 * std::max(1.0, std::abs(r)) && r.real() > 1e-9)
      w.push_back(r.real());
  std::sort(w.begin(), w.end());
  return w;
}

struct Exact {
  std::vector<double> gain_crossovers, phase_crossovers;
};

Exact ExactCrossings(const TransferFunction& l) {
  const Polynomial nr = AtJw(l.num(), true), ni = AtJw(l.num(), false);
  const Polynomial dr = AtJw(l.den(), true), di = AtJw(l.den(), false);
  Exact e;
  e.gain_crossovers = PositiveRealRoots(nr * nr + ni * ni - dr * dr - di * di);
  // Im(N conj(D)) = ni dr - nr di; keep the crossings where L is real and negative.
  for (double w : PositiveRealRoots(ni * dr - nr * di))
    if (l.FrequencyResponse(w).real() < 0) e.phase_crossovers.push_back(w);
  return e;
}

TEST(Margins, PapersLoopMatchesGnuOctave) {
  // GNU Octave margin(tf([0.074 10],1) * G): pm = 83.9819386078186 at 8.73553259237917 rad/s,
  // no phase crossover. The text's gains: pm = 38.5288670324091 at 293.988884732188 rad/s.
  const Margins m = ComputeMargins(LoopTransfer({10.0, 0.0, 0.074, 0.0}, PaperEq11()));
  EXPECT_NEAR(m.phase_margin_deg(), 83.9819386078186, 1e-6 * 84);
  EXPECT_NEAR(m.gain_crossover_rad_s(), 8.73553259237917, 1e-6 * 8.7);
  EXPECT_TRUE(std::isinf(m.gain_margin_db()));
  EXPECT_NEAR(m.delay_margin_s(), 83.9819386078186 * M_PI / 180 / 8.73553259237917, 1e-8);
  const Margins text = ComputeMargins(LoopTransfer({0.074, 0.0, 10.46, 0.0}, PaperEq11()));
  EXPECT_NEAR(text.phase_margin_deg(), 38.5288670324091, 1e-6 * 38.5);
  EXPECT_NEAR(text.gain_crossover_rad_s(), 293.988884732188, 1e-6 * 294);
}

TEST(Margins, EveryCrossingOfAConditionallyStableLoop) {
  // L = 200 (s + 1)^2 / (s^3 (s + 20)^2): the phase starts at -270 deg, rises above -180 and falls
  // back, so it crosses -180 deg twice. GNU Octave's margin: gm = 1.24706878003181 at
  // 1.11847269287989 rad/s, gain crossover at 0.998755822773776 rad/s.
  const Polynomial s_plus_1({1, 1}), s_plus_20({1, 20});
  const TransferFunction l(Polynomial({200}) * s_plus_1 * s_plus_1,
                           Polynomial({1, 0, 0, 0}) * s_plus_20 * s_plus_20);
  const Margins m = ComputeMargins(l);
  const Exact e = ExactCrossings(l);
  ASSERT_EQ(m.gain_margins_db.size(), e.phase_crossovers.size());
  ASSERT_EQ(m.phase_margins_deg.size(), e.gain_crossovers.size());
  ASSERT_EQ(e.phase_crossovers.size(), 2u);
  for (std::size_t i = 0; i < e.phase_crossovers.size(); ++i) {
    const double w = e.phase_crossovers[i];
    EXPECT_NEAR(m.gain_margins_db[i].frequency_rad_s, w, 1e-9 * w);
    EXPECT_NEAR(m.gain_margins_db[i].margin, -20 * std::log10(std::abs(l.FrequencyResponse(w))),
                1e-6);
  }
  for (std::size_t i = 0; i < e.gain_crossovers.size(); ++i)
    EXPECT_NEAR(m.phase_margins_deg[i].frequency_rad_s, e.gain_crossovers[i],
                1e-9 * e.gain_crossovers[i]);
  EXPECT_NEAR(m.gain_margin_db(), 20 * std::log10(1.24706878003181), 1e-6);
  EXPECT_NEAR(m.phase_crossover_rad_s(), 1.11847269287989, 1e-6);
  EXPECT_NEAR(m.gain_crossover_rad_s(), 0.998755822773776, 1e-6);
}

TEST(Margins, ResonantLoopWithSeveralGainCrossovers) {
  // L = (s^2 + 0.05 s + 1) / (s (s^2 + 0.1 s + 4)): |L| falls through 1 near 0.25 rad/s, dips at
  // the antiresonance and the resonance at 2 rad/s lifts it above 1 again: three crossovers.
  const TransferFunction l(Polynomial({1.0, 0.05, 1.0}), Polynomial({1, 0.1, 4, 0}));
  const Margins m = ComputeMargins(l);
  const Exact e = ExactCrossings(l);
  ASSERT_EQ(e.gain_crossovers.size(), 3u);
  ASSERT_EQ(m.phase_margins_deg.size(), e.gain_crossovers.size());
  for (std::size_t i = 0; i < e.gain_crossovers.size(); ++i) {
    const double w = e.gain_crossovers[i];
    EXPECT_NEAR(m.phase_margins_deg[i].frequency_rad_s, w, 1e-9 * w);
    const double pm = std::arg(l.FrequencyResponse(w)) * 180 / M_PI + 180.0;
    const double wrapped = pm - 360.0 * std::floor((pm + 180.0) / 360.0);
    EXPECT_NEAR(m.phase_margins_deg[i].margin, wrapped, 1e-6);
  }
}

// A lightly damped resonance that peaks just above 0 dB (an oil column at 460 rad/s, damping
// 0.004, as a press's): the two crossings 1 % apart about the peak are roots of |N|^2 - |D|^2
// that rounding can turn into a complex pair; a press's loop was once reported with one
// crossover where it had three.
TEST(Margins, APairOfCrossingsAtALightlyDampedPeakJustAbove0Db) {
  // L = K w^2 / (s (s^2 + 2 z w s + w^2)): |L(jw)| = K / (2 z w), +0.17 dB at K = 1.02 (2 z w).
  const double w = 460.0, z = 0.004, k = 1.02 * 2.0 * z * w;
  const TransferFunction l(Polynomial({k * w * w}), Polynomial({1.0, 2.0 * z * w, w * w, 0.0}));
  const Margins m = ComputeMargins(l);
  const Exact e = ExactCrossings(l);
  ASSERT_EQ(e.gain_crossovers.size(), 3u);
  ASSERT_EQ(m.phase_margins_deg.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i)
    EXPECT_NEAR(m.phase_margins_deg[i].frequency_rad_s, e.gain_crossovers[i],
                1e-9 * e.gain_crossovers[i]);
}

// L(s / alpha): the same margins at alpha times the frequencies.
TransferFunction TimeScaled(const TransferFunction& g, double alpha) {
  const auto scale = [&](const Polynomial& p) {
    std::vector<double> c = p.coefficients();
    for (int k = 0; k <= p.degree(); ++k)
      c[static_cast<std::size_t>(p.degree() - k)] *= std::pow(alpha, -k);
    return Polynomial(c);
  };
  return TransferFunction(scale(g.num()), scale(g.den()));
}

TEST(Margins, PapersPlantWithUnitGainCrossesBelowOneRadPerSecond) {
  // Issue 10: analyze --pd 1,0 printed no phase margin. Reference: bisection of |L(jw)| = 1 on a
  // 200000-point log grid over 1e-3..1e4 rad/s in Python's complex arithmetic.
  const TransferFunction l = LoopTransfer({1.0, 0.0, 0.0, 0.0}, PaperEq11());
  const Margins m = ComputeMargins(l);
  ASSERT_EQ(m.phase_margins_deg.size(), 1u);
  EXPECT_NEAR(m.gain_crossover_rad_s(), 0.8779662456731105, 1e-12);
  EXPECT_NEAR(m.phase_margin_deg(), 89.02110118503049, 1e-9);
  EXPECT_NEAR(std::abs(l.FrequencyResponse(m.gain_crossover_rad_s())), 1.0, 1e-13);
  // K / (s (s^2 + a s + b)) is real and negative at w^2 = b, where |L| = K / (a b).
  ASSERT_EQ(m.gain_margins_db.size(), 1u);
  EXPECT_NEAR(m.phase_crossover_rad_s(), std::sqrt(10560.0), 1e-9);
  EXPECT_NEAR(m.gain_margin_db(), 20 * std::log10(205.5 * 10560 / 9272), 1e-9);
}

TEST(Margins, AnIntegratorCrossesAtItsGainInAnyDecade) {
  // K / s: |L| = K / w, phase -90 deg: PM 90 deg at w = K, no phase crossover.
  for (double k : {1e-5, 1e-2, 1.0, 3e4, 1e7}) {
    const Margins m = ComputeMargins(TransferFunction(Polynomial({k}), Polynomial({1.0, 0.0})));
    ASSERT_EQ(m.phase_margins_deg.size(), 1u) << k;
    EXPECT_NEAR(m.gain_crossover_rad_s(), k, 1e-12 * k);
    EXPECT_NEAR(m.phase_margin_deg(), 90.0, 1e-9);
    EXPECT_NEAR(m.delay_margin_s(), M_PI / 2 / k, 1e-12 / k);
    EXPECT_TRUE(m.gain_margins_db.empty());
    EXPECT_TRUE(std::isinf(m.gain_margin_db()));
  }
}

TEST(Margins, IntegratorWithALagOfTheIssue) {
  // 100 / (s (s + 100)): 100 = w sqrt(w^2 + 100^2), so w^2 = (sqrt(1e8 + 4e4) - 1e4) / 2, and
  // PM = 90 - atan(w / 100) deg. Issue 10: no phase margin was printed.
  const Margins m = ComputeMargins(TransferFunction(Polynomial({100}), Polynomial({1, 100, 0})));
  const double w = std::sqrt((std::sqrt(1e8 + 4e4) - 1e4) / 2);
  ASSERT_EQ(m.phase_margins_deg.size(), 1u);
  EXPECT_NEAR(m.gain_crossover_rad_s(), w, 1e-12);
  EXPECT_NEAR(m.phase_margin_deg(), 90 - std::atan(w / 100) * 180 / M_PI, 1e-9);
  EXPECT_TRUE(m.gain_margins_db.empty());
}

TEST(Margins, DoubleIntegratorWithALeadFarBelowAndAbove) {
  // K (s + a) / s^2: K^2 (w^2 + a^2) = w^4, PM = atan(w / a); the phase only tends to -180 deg
  // as w -> 0, so there is no phase crossover.
  for (const auto& [k, a] : {std::pair(1e-3, 1e-4), std::pair(5e4, 2e4)}) {
    const Margins m =
        ComputeMargins(TransferFunction(Polynomial({k, k * a}), Polynomial({1, 0, 0})));
    const double w = std::sqrt((k * k + std::sqrt(k * k * k * k + 4 * k * k * a * a)) / 2);
    ASSERT_EQ(m.phase_margins_deg.size(), 1u) << k;
    EXPECT_NEAR(m.gain_crossover_rad_s(), w, 1e-11 * w);
    EXPECT_NEAR(m.phase_margin_deg(), std::atan(w / a) * 180 / M_PI, 1e-8);
    EXPECT_TRUE(m.gain_margins_db.empty()) << k;
  }
}

TEST(Margins, DoubleIntegratorWithALagHasANegativeMargin) {
  // 1 / (s^2 (s + 1)): w^4 (w^2 + 1) = 1, i.e. x^3 + x^2 - 1 = 0 with x = w^2, whose one real
  // root is 0.7548776662466923 (by hand: Cardano); the phase is -180 - atan(w) deg.
  const Margins m = ComputeMargins(TransferFunction(Polynomial({1}), Polynomial({1, 1, 0, 0})));
  const double w = std::sqrt(0.7548776662466923);
  ASSERT_EQ(m.phase_margins_deg.size(), 1u);
  EXPECT_NEAR(m.gain_crossover_rad_s(), w, 1e-12);
  EXPECT_NEAR(m.phase_margin_deg(), -std::atan(w) * 180 / M_PI, 1e-9);
  EXPECT_TRUE(m.gain_margins_db.empty());
}

TEST(Margins, UnstableOpenLoopHasItsGainMarginAtZeroFrequency) {
  // 2 / (s - 1): |L| = 1 at w = sqrt(3), phase -180 + atan(w) deg: PM 60 deg. At w = 0, L = -2:
  // halving the gain (-6.02 dB) moves the closed-loop pole 1 - 2 to zero.
  const Margins m = ComputeMargins(TransferFunction(Polynomial({2}), Polynomial({1, -1})));
  ASSERT_EQ(m.phase_margins_deg.size(), 1u);
  EXPECT_NEAR(m.gain_crossover_rad_s(), std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(m.phase_margin_deg(), 60.0, 1e-9);
  ASSERT_EQ(m.gain_margins_db.size(), 1u);
  EXPECT_EQ(m.phase_crossover_rad_s(), 0.0);
  EXPECT_NEAR(m.gain_margin_db(), -20 * std::log10(2.0), 1e-12);
}

TEST(Margins, PadeDelay) {
  // K / s times the first-order Pade (1 - sT/2) / (1 + sT/2), whose gain is 1 at every w and phase
  // -2 atan(wT/2): the gain crossover stays at w = K with PM = 90 - 2 atan(KT/2) deg, and the
  // phase is -180 deg at w = 2/T, where |L| = KT/2.
  for (const auto& [k, t] : {std::pair(10.0, 0.05), std::pair(0.02, 30.0)}) {
    const TransferFunction l(Polynomial({-k * t / 2, k}), Polynomial({t / 2, 1, 0}));
    const Margins m = ComputeMargins(l);
    ASSERT_EQ(m.phase_margins_deg.size(), 1u);
    EXPECT_NEAR(m.gain_crossover_rad_s(), k, 1e-12 * k);
    EXPECT_NEAR(m.phase_margin_deg(), 90 - 2 * std::atan(k * t / 2) * 180 / M_PI, 1e-9);
    ASSERT_EQ(m.gain_margins_db.size(), 1u);
    EXPECT_NEAR(m.phase_crossover_rad_s(), 2 / t, 1e-12 * 2 / t);
    EXPECT_NEAR(m.gain_margin_db(), 20 * std::log10(2 / (k * t)), 1e-9);
  }
}

TEST(Margins, ThePapersLoopScaledInFrequency) {
  // L(s / alpha) has L's margins at alpha times its frequencies: Octave's values for the paper's
  // loop (PM 83.9819386078186 deg at 8.73553259237917 rad/s) moved to 8.7e-4 and 8.7e4 rad/s.
  const TransferFunction l = LoopTransfer({10.0, 0.0, 0.074, 0.0}, PaperEq11());
  for (double alpha : {1e-4, 1e4}) {
    const Margins m = ComputeMargins(TimeScaled(l, alpha));
    ASSERT_EQ(m.phase_margins_deg.size(), 1u) << alpha;
    EXPECT_NEAR(m.phase_margin_deg(), 83.9819386078186, 1e-6 * 84);
    EXPECT_NEAR(m.gain_crossover_rad_s(), 8.73553259237917 * alpha, 1e-6 * 8.7 * alpha);
    EXPECT_TRUE(m.gain_margins_db.empty());
  }
}

TEST(Margins, DiscreteIntegratorHasItsGainMarginAtNyquist) {
  // K T / (z - 1): e^{jwT} - 1 = 2j sin(wT/2) e^{jwT/2}, so |L| = K T / (2 sin(wT/2)) and the
  // phase is -90 - wT/2 (rad to deg): |L| = 1 at sin(wT/2) = KT/2, PM = 90 deg - wT/2; the phase
  // reaches -180 deg at the Nyquist frequency pi/T, where |L| = KT/2.
  const double k = 1.0, t = 0.1;
  const Margins m = ComputeMargins(TransferFunction(Polynomial({k * t}), Polynomial({1, -1}), t));
  const double wc = 2 * std::asin(k * t / 2) / t;
  ASSERT_EQ(m.phase_margins_deg.size(), 1u);
  EXPECT_NEAR(m.gain_crossover_rad_s(), wc, 1e-12);
  EXPECT_NEAR(m.phase_margin_deg(), 90 - wc * t / 2 * 180 / M_PI, 1e-9);
  ASSERT_EQ(m.gain_margins_db.size(), 1u);
  EXPECT_NEAR(m.phase_crossover_rad_s(), M_PI / t, 1e-12);
  EXPECT_NEAR(m.gain_margin_db(), 20 * std::log10(2 / (k * t)), 1e-9);
}

TEST(Bode, PhaseIsContinuousAndStartsAtMinus90PerIntegrator) {
  const std::vector<BodePoint> b = Bode(PaperEq11(), LogSpace(0.01, 1e4, 500));
  const auto valve_deg = [](double w) {
    return std::arg(Complex(10560.0 - w * w, 205.5 * w)) * 180 / M_PI;
  };
  EXPECT_NEAR(b.front().phase_deg, -90.0 - valve_deg(0.01), 1e-9);
  EXPECT_NEAR(b.back().phase_deg, -90.0 - valve_deg(1e4), 1e-9);
  for (std::size_t i = 1; i < b.size(); ++i)
    ASSERT_LT(std::abs(b[i].phase_deg - b[i - 1].phase_deg), 5.0);
  EXPECT_NEAR(b.front().magnitude_db, 20 * std::log10(9272.0 / 10560.0 / 0.01), 1e-3);
  // A right-half-plane pole: 1 / (s - 1) starts at -180 deg.
  const TransferFunction rhp(Polynomial({1.0}), Polynomial({1.0, -1.0}));
  EXPECT_NEAR(PhaseDeg(rhp, 1e-4), -180.0, 0.01);
}

}  // namespace
}  // namespace hydroservo
