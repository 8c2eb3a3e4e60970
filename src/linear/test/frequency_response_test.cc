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
