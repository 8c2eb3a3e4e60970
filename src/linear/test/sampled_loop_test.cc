#include "linear/sampled_loop.h"

#include <cmath>

#include <gtest/gtest.h>

#include "linear/frequency_response.h"
#include "linear/pole_placement.h"
#include "linear/time_response.h"
#include "model/linearize.h"

namespace hydroservo {
namespace {

// The paper's 5-state plant at rest, command V to position m, and the sampled PD's gains.
TransferFunction PaperPlant() { return Linearize(PlantParameters{}, {}).full; }
constexpr double kPeriodS = 1e-3;
const SampledPid kPd{1000.0, 0.0, 7.4, 0.005};

// The largest |z| of the unity-feedback closed loop of k L.
double LargestPoleModulus(const TransferFunction& loop, double k) {
  double largest = 0.0;
  for (const Complex& p :
       Feedback(TransferFunction(loop.num() * k, loop.den(), loop.sample_time_s())).Poles())
    largest = std::max(largest, std::abs(p));
  return largest;
}

TEST(HeldAndDelayed, IntegratorByTheModifiedZTransform) {
  // K / s behind a hold and a delay of (l + f) T: x_{k+1} = x_k + K T ((1 - f) u_{k-l} +
  // f u_{k-l-1}), so G(z) = K T ((1 - f) z + f) / (z^{l+1} (z - 1)).
  const double k = 3.0, t = 2e-3;
  const TransferFunction g(Polynomial({k}), Polynomial({1.0, 0.0}));
  for (const double samples : {0.0, 1.0, 2.0, 0.3, 1.75}) {
    const int l = static_cast<int>(std::floor(samples));
    const double f = samples - l;
    const TransferFunction d = HeldAndDelayed(g, t, samples * t);
    for (const double w : {1.0, 40.0, 700.0, 1500.0}) {
      const Complex z = std::polar(1.0, w * t);
      const Complex want = k * t * ((1.0 - f) * z + f) / (std::pow(z, l + 1) * (z - 1.0));
      EXPECT_NEAR(std::abs(d.FrequencyResponse(w) / want - 1.0), 0.0, 1e-10)
          << samples << " samples at " << w << " rad/s";
    }
  }
}

TEST(HeldAndDelayed, FirstOrderLagByTheModifiedZTransform) {
  // a / (s + a): Gamma_0 = 1 - e^{-a (1 - f) T}, Gamma_1 = e^{-a (1 - f) T} - e^{-a T}.
  const double a = 300.0, t = 1e-3, f = 0.4;
  const TransferFunction g(Polynomial({a}), Polynomial({1.0, a}));
  const double p = std::exp(-a * t), late = std::exp(-a * (1.0 - f) * t);
  const TransferFunction d = HeldAndDelayed(g, t, (2.0 + f) * t);
  for (const double w : {5.0, 200.0, 3000.0}) {
    const Complex z = std::polar(1.0, w * t);
    const Complex want = ((1.0 - late) * z + (late - p)) / (std::pow(z, 3) * (z - p));
    EXPECT_NEAR(std::abs(d.FrequencyResponse(w) / want - 1.0), 0.0, 1e-10) << w;
  }
}

TEST(SampledPid, TransferIsTheDifferenceEquation) {
  // The impulse response of C(z) against the difference equation run on y = delta_k:
  // u_k = -(Kp y_k + I_k - Kd v_k) with e = -y (the command's sign turned for C = -u / y).
  const SampledPid c{800.0, 1500.0, 6.0, 0.004};
  const double t = 1e-3, a = std::exp(-t / c.filter_time_constant_s);
  const TransferFunction tf = c.Transfer(t);
  // Long division of num(z) / den(z) in powers of z^-1.
  std::vector<double> num = tf.num().coefficients(), den = tf.den().coefficients();
  num.insert(num.begin(), den.size() - num.size(), 0.0);
  double integral = 0.0, velocity = 0.0, previous = 0.0;
  std::vector<double> h;
  for (int k = 0; k < 12; ++k) {
    const double y = k == 0 ? 1.0 : 0.0, e = -y;
    velocity = a * velocity + (1.0 - a) * (y - previous) / t;
    previous = y;
    const double u = c.kp * e + integral - c.kd * velocity;
    integral += c.ki * t * e;
    h.push_back(-u);
  }
  std::vector<double> rest = num;
  for (int k = 0; k < 12; ++k) {
    const double q =
        (k < static_cast<int>(rest.size()) ? rest[static_cast<std::size_t>(k)] : 0.0) / den.front();
    EXPECT_NEAR(q, h[static_cast<std::size_t>(k)], 1e-9 * std::abs(c.kp)) << "sample " << k;
    for (std::size_t i = 0; i < den.size(); ++i) {
      const std::size_t at = static_cast<std::size_t>(k) + i;
      if (at >= rest.size()) rest.resize(at + 1, 0.0);
      rest[at] -= q * den[i];
    }
  }
}

TEST(SampledLoop, GainMarginGainPutsAClosedLoopPoleOnTheUnitCircle) {
  for (const int delay : {0, 1, 2}) {
    const TransferFunction l = SampledLoopTransfer(kPd, PaperPlant(), kPeriodS, delay * kPeriodS);
    const Margins m = ComputeMargins(l);
    ASSERT_TRUE(std::isfinite(m.gain_margin_db())) << delay;
    const double k = std::pow(10.0, m.gain_margin_db() / 20.0);
    EXPECT_NEAR(LargestPoleModulus(l, k), 1.0, 1e-6) << delay;
    EXPECT_LT(LargestPoleModulus(l, 0.98 * k), 1.0) << delay;
    EXPECT_GT(LargestPoleModulus(l, 1.02 * k), 1.0) << delay;
    // k L at the phase crossover is -1.
    const Complex at = l.FrequencyResponse(m.phase_crossover_rad_s()) * k;
    EXPECT_NEAR(std::abs(at + 1.0), 0.0, 1e-8) << delay;
    EXPECT_NEAR(std::abs(l.FrequencyResponse(m.gain_crossover_rad_s())), 1.0, 1e-10);
  }
}

TEST(SampledLoop, DelayMarginAsAFractionalDelayPutsAPoleOnTheUnitCircle) {
  // The delay margin added to the loop's delay, exactly (a fraction of a sample), brings the
  // closed loop to the edge: a pole on the unit circle at the gain crossover.
  const TransferFunction l = SampledLoopTransfer(kPd, PaperPlant(), kPeriodS, kPeriodS);
  const Margins m = ComputeMargins(l);
  const double extra_s = m.delay_margin_s();
  ASSERT_TRUE(std::isfinite(extra_s));
  const TransferFunction edge =
      SampledLoopTransfer(kPd, PaperPlant(), kPeriodS, kPeriodS + extra_s);
  EXPECT_NEAR(LargestPoleModulus(edge, 1.0), 1.0, 1e-6);
  const TransferFunction beyond =
      SampledLoopTransfer(kPd, PaperPlant(), kPeriodS, kPeriodS + 1.1 * extra_s);
  EXPECT_GT(LargestPoleModulus(beyond, 1.0), 1.0);
}

TEST(SampledLoop, ApproachesTheContinuousLoopAsTheSampleRateRises) {
  // At 20 kHz with no delay the hold and the backward difference lag by about w T / 2 each: the
  // phase margin within w_c T of the continuous PD's (tau = 0: the velocity a plain difference),
  // the gain margin within 0.3 dB (29.30 dB; 26.36 dB at 1 kHz). Much faster sampling crowds the
  // poles at z = 1 beyond what the z-polynomials resolve (the README's margins section).
  const SampledPid pd{1000.0, 0.0, 7.4, 0.0};
  const double t = 5e-5;
  const Margins sampled = ComputeMargins(SampledLoopTransfer(pd, PaperPlant(), t, 0.0));
  const Margins continuous = ComputeMargins(LoopTransfer({1000.0, 0.0, 7.4, 0.0}, PaperPlant()));
  const double wc = continuous.gain_crossover_rad_s();
  EXPECT_NEAR(sampled.gain_crossover_rad_s(), wc, 1e-4 * wc);
  EXPECT_LT(sampled.phase_margin_deg(), continuous.phase_margin_deg());
  EXPECT_GT(sampled.phase_margin_deg(), continuous.phase_margin_deg() - wc * t * 180.0 / M_PI);
  EXPECT_LT(sampled.gain_margin_db(), continuous.gain_margin_db());
  EXPECT_GT(sampled.gain_margin_db(), continuous.gain_margin_db() - 0.3);
}

TEST(SampledLoop, ASampledIntegratorsPoleIsAtOneExactly) {
  // The plant's integrator and the PID's are at z = 1 only to rounding once expanded into
  // coefficients: they once gave a phase crossover at 0 rad/s (-inf dB) or at 0.004 rad/s
  // (-97 dB), a "stable" open loop and a step response of 7e8 samples (20 GB).
  const TransferFunction l = SampledLoopTransfer({500.0, 100.0, 3.0, 0.0}, PaperPlant(), 5e-4, 0.0);
  for (const Crossing& c : ComputeMargins(l).gain_margins_db)
    EXPECT_GT(c.frequency_rad_s, 10.0) << c.margin << " dB";
  EXPECT_FALSE(l.IsStable());
  EXPECT_TRUE(std::isinf(l.DcGain()));
  EXPECT_FALSE(ComputeStepInfo(l, {}).bounded);
  EXPECT_TRUE(Feedback(l).IsStable());
  // Type 2: exactly 1, to what the expanded polynomials keep at z = 1 (1.00001).
  EXPECT_NEAR(Feedback(l).DcGain(), 1.0, 1e-4);
}

TEST(SampledLoop, RefusesBadInput) {
  EXPECT_THROW(HeldAndDelayed(PaperPlant(), 0.0, 0.0), std::invalid_argument);
  EXPECT_THROW(HeldAndDelayed(PaperPlant(), 1e-3, -1e-3), std::invalid_argument);
  EXPECT_THROW(
      HeldAndDelayed(TransferFunction(Polynomial({1.0}), Polynomial({1.0, 0.5}), 1e-3), 1e-3, 0.0),
      std::invalid_argument);
}

}  // namespace
}  // namespace hydroservo
