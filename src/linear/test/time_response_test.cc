#include "linear/time_response.h"

#include <cmath>

#include <gtest/gtest.h>

#include "linear/pole_placement.h"
#include "model/linearize.h"

namespace hydroservo {
namespace {

TEST(StepInfo, MatchesMatlabsPublishedExampleToItsGrid) {
  // MATLAB documentation, "Numeric Values of Time-Domain System Characteristics":
  // H = tf([8 18 32],[1 6 14 24]) gives RiseTime 0.2087, SettlingTime 3.4972, SettlingMin 1.1956,
  // SettlingMax 1.6871, Overshoot 26.5302, Peak 1.6871, PeakTime 0.5987; 0.5 %: 4.8896.
  // MATLAB reads the peak off its simulation grid (about 0.01 s here); hydroservo refines it on the
  // exact response, so the peak is a little higher and later. The exact values are checked
  // against partial fractions below.
  const TransferFunction h(Polynomial({8, 18, 32}), Polynomial({1, 6, 14, 24}));
  const StepInfo s = ComputeStepInfo(h);
  ASSERT_TRUE(s.bounded);
  EXPECT_NEAR(s.rise_time_s, 0.2087, 5e-5);
  EXPECT_NEAR(s.settling_time_s, 3.4972, 1e-4);
  EXPECT_NEAR(s.settling_min, 1.1956, 5e-5);
  EXPECT_NEAR(s.settling_max, 1.6871, 2e-4);
  EXPECT_NEAR(s.overshoot_percent, 26.5302, 0.02);
  EXPECT_NEAR(s.peak, 1.6871, 2e-4);
  EXPECT_NEAR(s.peak_time_s, 0.5987, 0.01);
  EXPECT_NEAR(s.steady_state, 32.0 / 24.0, 1e-14);
  StepInfoOptions tight;
  tight.settling_threshold = 0.005;
  EXPECT_NEAR(ComputeStepInfo(h, tight).settling_time_s, 4.8896, 2e-4);
}

// Step response of a system with distinct poles: y(t) = G(0) + sum_i r_i e^{p_i t},
// r_i = N(p_i) / (p_i D'(p_i)), an independent route to the exact response.
double PartialFractionStep(const TransferFunction& g, double t) {
  const Polynomial d = g.den().Derivative();
  Complex v = g.num()(0.0) / g.den()(0.0);
  for (const Complex& p : g.Poles()) v += g.num()(p) / (p * d(p)) * std::exp(p * t);
  return v.real();
}

TEST(StepInfo, PeakOfMatlabsExampleIsTheExactMaximum) {
  const TransferFunction h(Polynomial({8, 18, 32}), Polynomial({1, 6, 14, 24}));
  const StepInfo s = ComputeStepInfo(h);
  // The peak is where the impulse response (the derivative) vanishes; check by central differences
  // of the partial-fraction response.
  const double dt = 1e-6;
  EXPECT_NEAR(PartialFractionStep(h, s.peak_time_s), s.peak, 1e-12);
  EXPECT_LT(PartialFractionStep(h, s.peak_time_s - 1e-4), s.peak);
  EXPECT_LT(PartialFractionStep(h, s.peak_time_s + 1e-4), s.peak);
  EXPECT_NEAR(
      (PartialFractionStep(h, s.peak_time_s + dt) - PartialFractionStep(h, s.peak_time_s - dt)) /
          (2 * dt),
      0.0, 1e-6);
  EXPECT_NEAR(s.overshoot_percent, 100 * (s.peak - 4.0 / 3.0) / (4.0 / 3.0), 1e-9);
}

TEST(StepInfo, SecondOrderHasTheAnalyticPeakAndOvershoot) {
  const double z = 0.3, wn = 40.0, wd = wn * std::sqrt(1 - z * z);
  const TransferFunction g(Polynomial({wn * wn}), Polynomial({1, 2 * z * wn, wn * wn}));
  const StepInfo s = ComputeStepInfo(g);
  EXPECT_NEAR(s.peak_time_s, M_PI / wd, 1e-9);
  EXPECT_NEAR(s.overshoot_percent, 100 * std::exp(-M_PI * z / std::sqrt(1 - z * z)), 1e-7);
  EXPECT_NEAR(s.peak, 1 + std::exp(-M_PI * z / std::sqrt(1 - z * z)), 1e-9);
}

TEST(StepInfo, FirstOrderHasTheAnalyticRiseAndSettlingTimes) {
  const TransferFunction g(Polynomial({5.0}), Polynomial({0.2, 1.0}));  // 5 / (0.2 s + 1)
  const StepInfo s = ComputeStepInfo(g);
  EXPECT_NEAR(s.rise_time_s, 0.2 * std::log(9.0), 1e-9);
  EXPECT_NEAR(s.settling_time_s, 0.2 * std::log(50.0), 1e-9);
  EXPECT_NEAR(s.steady_state, 5.0, 1e-14);
  EXPECT_EQ(s.overshoot_percent, 0.0);
}

TEST(StepInfo, AMonotoneStepPeaksAtItsFinalValueAsTimeGoesToInfinity) {
  // Issue 10: the last sample of the window was reported as the peak (0.998945 at 0.7018 s for
  // the paper's loop). sup |y| over t >= 0 of 5 (1 - e^{-5t}) is 5, never reached.
  const StepInfo first = ComputeStepInfo(TransferFunction(Polynomial({5.0}), Polynomial({0.2, 1})));
  EXPECT_EQ(first.peak, 5.0);
  EXPECT_TRUE(std::isinf(first.peak_time_s));
  // The paper's closed loop is monotone too (three real poles, overshoot 0): peak 1 at infinity.
  const StepInfo paper =
      ComputeStepInfo(Feedback(LoopTransfer({10.0, 0.0, 0.074, 0.0}, PaperEq11())));
  EXPECT_NEAR(paper.peak, 1.0, 1e-12);
  EXPECT_TRUE(std::isinf(paper.peak_time_s));
  // An undershoot larger than the final value is the peak, reached: (1 - 10 s) / (s + 1)^2 has
  // y = 1 - (1 + 11 t) e^{-t}, least at t = 10/11 where y = 1 - 11 e^{-10/11}.
  const StepInfo nmp =
      ComputeStepInfo(TransferFunction(Polynomial({-10.0, 1.0}), Polynomial({1.0, 2.0, 1.0})));
  EXPECT_NEAR(nmp.peak_time_s, 10.0 / 11.0, 1e-9);
  EXPECT_NEAR(nmp.peak, 11 * std::exp(-10.0 / 11.0) - 1, 1e-12);
}

// The paper's closed loop has three real poles.
TEST(StepInfo, PapersClosedLoopAgreesWithItsPartialFractions) {
  const TransferFunction t = Feedback(LoopTransfer({10.0, 0.0, 0.074, 0.0}, PaperEq11()));
  const auto y = [&](double time) { return PartialFractionStep(t, time); };
  const auto first_time = [&](double level) {
    double a = 0.0, b = 5.0;
    for (int i = 0; i < 200; ++i) {
      const double m = 0.5 * (a + b);
      (y(m) < level ? a : b) = m;
    }
    return a;
  };
  const StepInfo s = ComputeStepInfo(t);
  EXPECT_NEAR(s.rise_time_s, first_time(0.9) - first_time(0.1), 1e-9);
  EXPECT_NEAR(s.settling_time_s, first_time(0.98), 1e-9);  // monotone: error peak is y_final
  EXPECT_NEAR(s.overshoot_percent, 0.0, 1e-9);
  const TimeResponse r = StepResponse(t, 1.0, 101);
  for (std::size_t i = 0; i < r.t_s.size(); ++i) EXPECT_NEAR(r.y[i], y(r.t_s[i]), 1e-10);
}

TEST(StepInfo, IntegratorsAndUnstableSystemsAreReportedAsSuch) {
  EXPECT_FALSE(ComputeStepInfo(PaperEq11()).bounded);
  const TransferFunction unstable(Polynomial({1.0}), Polynomial({1.0, -2.0}));
  const StepInfo s = ComputeStepInfo(unstable);
  EXPECT_FALSE(s.bounded);
  EXPECT_TRUE(std::isnan(s.rise_time_s));
}

TEST(TimeResponse, ZeroOrderHoldIsExactForHeldInputsAndImpulseIsTheDerivative) {
  // x' = -2 x + u, u = 1 then 0: y(t) = (1 - e^{-2t}) / 2, then decays from y(1).
  const TransferFunction g(Polynomial({1.0}), Polynomial({1.0, 2.0}));
  std::vector<double> u(201, 0.0);
  for (int i = 0; i < 100; ++i) u[static_cast<std::size_t>(i)] = 1.0;
  const TimeResponse r = ForcedResponse(g, u, 0.01);
  const double y1 = 0.5 * (1 - std::exp(-2.0));
  EXPECT_NEAR(r.y[100], y1, 1e-14);
  EXPECT_NEAR(r.y[200], y1 * std::exp(-2.0), 1e-14);
  const TimeResponse h = ImpulseResponse(g, 1.0, 11);
  for (std::size_t i = 0; i < h.t_s.size(); ++i)
    EXPECT_NEAR(h.y[i], std::exp(-2.0 * h.t_s[i]), 1e-14);
}

TEST(StepResponse, WidelySpreadPolesMatchPartialFractions) {
  // poles from 1 to 1e6 rad/s: the companion form's entries span 1 to 1e13, and its matrix
  // exponential without balancing lost about five digits (the linearized 5-state plant's step was
  // 2e-5 off, negative at first). Reference: y = 1 + sum_i K e^{p_i t} / (p_i prod_j (p_i - p_j)).
  const std::vector<double> p{-1.0, -1e2, -1e4, -1e6};
  double k = 1.0;
  for (double pi : p) k *= -pi;
  std::vector<Complex> roots(p.begin(), p.end());
  const TransferFunction g(Polynomial({k}), Polynomial::FromRoots(roots));
  const TimeResponse r = StepResponse(g, 5.0, 5001);
  double worst = 0.0;
  for (std::size_t n = 0; n < r.t_s.size(); ++n) {
    double y = 1.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      double d = p[i];
      for (std::size_t j = 0; j < p.size(); ++j)
        if (j != i) d *= p[i] - p[j];
      y += k * std::exp(p[i] * r.t_s[n]) / d;
    }
    worst = std::max(worst, std::abs(r.y[n] - y));
  }
  EXPECT_LT(worst, 1e-10);
}

}  // namespace
}  // namespace hydroservo
