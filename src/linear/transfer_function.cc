#include "linear/transfer_function.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

namespace hydroservo {
namespace {

void RequireSameSampleTime(const TransferFunction& a, const TransferFunction& b) {
  if (a.sample_time_s() != b.sample_time_s())
    throw std::invalid_argument(
        fmt::format("systems with different sample times cannot be combined ({:g} s and {:g} s)",
                    a.sample_time_s(), b.sample_time_s()));
}

}  // namespace

TransferFunction::TransferFunction(Polynomial num, Polynomial den, double sample_time_s)
    : num_(std::move(num)), den_(std::move(den)), ts_(sample_time_s) {
  if (den_.is_zero()) throw std::invalid_argument("the denominator of a transfer function is zero");
  if (num_.degree() > den_.degree() && !num_.is_zero())
    throw std::invalid_argument(
        fmt::format("improper transfer function: numerator degree {} exceeds denominator degree {}",
                    num_.degree(), den_.degree()));
  if (!(ts_ >= 0.0) || !std::isfinite(ts_))
    throw std::invalid_argument(fmt::format("sample time {:g} s must be >= 0", ts_));
}

bool TransferFunction::IsStable() const {
  // A pole within rounding of the boundary (a pair at +-j computed as -5e-16 +- j) is on it: the
  // response does not decay, so the system is not (asymptotically) stable.
  constexpr double kBoundaryTolerance = 1e-9;
  const std::vector<Complex> poles = Poles();
  // A sampled integrator, expanded, leaves den(1) near zero and a pole only near 1. den(1) near
  // zero alone is no sign of it: roots crowding z = 1 inside the circle (a slow plant pole sampled
  // at 2 kHz, 0.99938) make it as small, and a new user's stable closed loop read "stable no".
  if (is_discrete() && den_.VanishesAtOne())
    for (const Complex& p : poles)
      if (std::abs(p - 1.0) <= 1e-5) return false;
  for (const Complex& p : poles) {
    const double scale = std::max(1.0, std::abs(p));
    if (is_discrete() ? std::abs(p) >= 1.0 - kBoundaryTolerance
                      : p.real() >= -kBoundaryTolerance * scale)
      return false;
  }
  return true;
}

double TransferFunction::DcGain() const {
  const double at = is_discrete() ? 1.0 : 0.0;
  const double n = num_(at);
  // A stable system has no pole at z = 1, however near to zero den(1) comes.
  const double d = is_discrete() && den_.VanishesAtOne() && !IsStable() ? 0.0 : den_(at);
  if (d == 0.0) {
    if (n == 0.0) return std::numeric_limits<double>::quiet_NaN();
    return std::copysign(std::numeric_limits<double>::infinity(), n * den_.leading());
  }
  return n / d;
}

Complex TransferFunction::FrequencyResponse(double w_rad_s) const {
  if (is_discrete()) return Evaluate(std::polar(1.0, w_rad_s * ts_));
  return Evaluate(Complex(0.0, w_rad_s));
}

TransferFunction TransferFunction::Normalized() const {
  const double k = 1.0 / den_.leading();
  return TransferFunction(num_ * k, den_ * k, ts_);
}

std::string PolynomialToString(const Polynomial& p, char variable) {
  std::string out;
  for (int power = p.degree(); power >= 0; --power) {
    const double c = p.coefficient(power);
    if (c == 0.0 && p.degree() > 0) continue;
    const double magnitude = std::abs(c);
    if (out.empty()) {
      if (c < 0) out += "-";
    } else {
      out += c < 0 ? " - " : " + ";
    }
    const bool unit = magnitude == 1.0 && power > 0;
    if (!unit) out += fmt::format("{:.6g}", magnitude);
    if (power > 0) out += fmt::format("{}{}", unit ? "" : " ", variable);
    if (power > 1) out += fmt::format("^{}", power);
  }
  return out;
}

std::string TransferFunction::ToString() const {
  const char v = is_discrete() ? 'z' : 's';
  std::string s =
      fmt::format("({}) / ({})", PolynomialToString(num_, v), PolynomialToString(den_, v));
  if (is_discrete()) s += fmt::format(", sample time {:g} s", ts_);
  return s;
}

TransferFunction Series(const TransferFunction& g1, const TransferFunction& g2) {
  RequireSameSampleTime(g1, g2);
  return TransferFunction(g1.num() * g2.num(), g1.den() * g2.den(), g1.sample_time_s());
}

TransferFunction Parallel(const TransferFunction& g1, const TransferFunction& g2) {
  RequireSameSampleTime(g1, g2);
  return TransferFunction(g1.num() * g2.den() + g2.num() * g1.den(), g1.den() * g2.den(),
                          g1.sample_time_s());
}

TransferFunction Feedback(const TransferFunction& g, const TransferFunction& h, int sign) {
  RequireSameSampleTime(g, h);
  if (sign != 1 && sign != -1) throw std::invalid_argument("feedback sign must be +1 or -1");
  // g / (1 - sign g h) = ng dh / (dg dh - sign ng nh)
  return TransferFunction(g.num() * h.den(), g.den() * h.den() - g.num() * h.num() * sign,
                          g.sample_time_s());
}

TransferFunction Feedback(const TransferFunction& g) {
  return Feedback(g, TransferFunction(Polynomial({1.0}), Polynomial({1.0}), g.sample_time_s()));
}

TransferFunction MinimalRealization(const TransferFunction& g, double tolerance) {
  std::vector<Complex> zeros = g.Zeros(), poles = g.Poles();
  std::vector<Complex> kept_poles;
  for (const Complex& p : poles) {
    auto match = zeros.end();
    for (auto z = zeros.begin(); z != zeros.end(); ++z)
      if (std::abs(*z - p) <= tolerance * std::max(1.0, std::abs(p))) {
        match = z;
        break;
      }
    if (match != zeros.end()) {
      zeros.erase(match);
    } else {
      kept_poles.push_back(p);
    }
  }
  const double gain = g.num().leading() / g.den().leading();
  return TransferFunction(Polynomial::FromRoots(zeros, gain), Polynomial::FromRoots(kept_poles),
                          g.sample_time_s());
}

}  // namespace hydroservo
