#include "linear/sampled_loop.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "linear/balance.h"
#include "linear/state_space.h"
#include "linear/time_response.h"

namespace hydroservo {
namespace {

void RequirePeriod(double sample_period_s) {
  if (!(sample_period_s > 0.0) || !std::isfinite(sample_period_s))
    throw std::invalid_argument(
        fmt::format("the sample period {:g} s must be > 0 and finite", sample_period_s));
}

// A delay within this share of a sample of a whole number of samples is that number: the
// rounding of (l + f) T / T, not a fraction of a sample to model.
constexpr double kWholeSampleShare = 1e-9;

// C (zI - A)^-1 B + D of a discrete realization whose poles are known: e^{pT} of the plant's
// poles (an integrator's exactly at z = 1) and the extra states'. The numerator is
// det(zI - A + B C) - det(zI - A) (ToTransferFunction's identity); a plant sampled fast has |G|
// of 1e-8 against its denominator, so the difference is formed for the input scaled to make
// |G| = 1 at z = j (a quarter of the sample rate) and scaled back.
TransferFunction DiscreteTransfer(StateSpace s, const std::vector<Complex>& poles) {
  const Eigen::Index n = s.order();
  const Complex z0(0.0, 1.0);
  const Eigen::MatrixXcd shifted = z0 * Eigen::MatrixXcd::Identity(n, n) - s.a.cast<Complex>();
  const Complex g0 =
      (s.c.cast<Complex>() * shifted.partialPivLu().solve(s.b.cast<Complex>()))(0, 0) + s.d(0, 0);
  const double k = std::isfinite(std::abs(g0)) && std::abs(g0) > 0.0 ? 1.0 / std::abs(g0) : 1.0;
  const Polynomial open = Polynomial::FromRoots(poles);
  const Polynomial closed = CharacteristicPolynomial(s.a - k * s.b * s.c);
  // What is left of a coefficient at rounding level of the two it came from is a zero.
  std::vector<double> num(static_cast<std::size_t>(n) + 1);
  for (int p = 0; p <= n; ++p) {
    const double o = open.coefficient(p), c = closed.coefficient(p), diff = c - o;
    num[static_cast<std::size_t>(n - p)] =
        std::abs(diff) <= 1e-10 * std::max(std::abs(o), std::abs(c)) ? 0.0 : diff / k;
  }
  return TransferFunction(Polynomial(num) + open * s.d(0, 0), open, s.sample_time_s);
}

}  // namespace

TransferFunction SampledPid::Transfer(double sample_period_s) const {
  RequirePeriod(sample_period_s);
  const double t = sample_period_s;
  const double a = filter_time_constant_s > 0.0 ? std::exp(-t / filter_time_constant_s) : 0.0;
  const Polynomial z_minus_1({1.0, -1.0}), z_minus_a({1.0, -a});
  // Kp + Kd (1 - a) (z - 1) / (T (z - a)), over (z - a).
  Polynomial num = z_minus_a * kp + z_minus_1 * (kd * (1.0 - a) / t);
  Polynomial den = z_minus_a;
  if (ki != 0.0) {  // + Ki T / (z - 1)
    num = num * z_minus_1 + z_minus_a * (ki * t);
    den = den * z_minus_1;
  }
  return TransferFunction(num, den, t);
}

TransferFunction HeldAndDelayed(const TransferFunction& plant, double sample_period_s,
                                double delay_s) {
  if (plant.is_discrete())
    throw std::invalid_argument("the held and delayed plant needs a continuous plant G(s)");
  RequirePeriod(sample_period_s);
  if (!(delay_s >= 0.0) || !std::isfinite(delay_s))
    throw std::invalid_argument(fmt::format("the delay {:g} s must be >= 0 and finite", delay_s));
  const double t = sample_period_s, samples = delay_s / t;
  const double whole = std::floor(samples + kWholeSampleShare);
  const double f = samples - whole > kWholeSampleShare ? samples - whole : 0.0;
  const StateSpace s = Balanced(ToStateSpace(plant));
  const Eigen::Index n = s.order();
  const ZeroOrderHold full = Discretize(s, t), late = Discretize(s, (1.0 - f) * t);
  StateSpace d{full.phi, late.gamma, s.c, s.d, t};
  if (f > 0.0) {
    // State [x_k; u_{k-l-1}], input u_{k-l}: the older command acts for the first f T.
    const Eigen::MatrixXd gamma_1 = late.phi * Discretize(s, f * t).gamma;
    d.a = Eigen::MatrixXd::Zero(n + 1, n + 1);
    d.a.topLeftCorner(n, n) = full.phi;
    d.a.topRightCorner(n, 1) = gamma_1;
    d.b = Eigen::MatrixXd::Zero(n + 1, 1);
    d.b.topRows(n) = late.gamma;
    d.b(n, 0) = 1.0;
    d.c = Eigen::MatrixXd::Zero(1, n + 1);
    d.c.leftCols(n) = s.c;
    d.c(0, n) = s.d(0, 0);  // y_k sees the held value that is still the older one at kT
    d.d = Eigen::MatrixXd::Zero(1, 1);
  }
  std::vector<Complex> poles;
  for (const Complex& p : plant.Poles()) poles.push_back(std::exp(p * t));
  if (f > 0.0) poles.emplace_back(0.0, 0.0);  // the older command's state
  const TransferFunction g = DiscreteTransfer(d, poles);
  std::vector<double> shift(static_cast<std::size_t>(whole) + 1, 0.0);
  shift.front() = 1.0;  // z^l
  return TransferFunction(g.num(), g.den() * Polynomial(shift), t);
}

TransferFunction SampledLoopTransfer(const SampledPid& c, const TransferFunction& plant,
                                     double sample_period_s, double delay_s) {
  return Series(c.Transfer(sample_period_s), HeldAndDelayed(plant, sample_period_s, delay_s));
}

}  // namespace hydroservo
