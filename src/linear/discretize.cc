#include "linear/discretize.h"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>
#include <unsupported/Eigen/MatrixFunctions>

#include "linear/state_space.h"
#include "linear/time_response.h"

namespace hydroservo {
namespace {

// sum_i b_i c^i (z - 1)^i (z + 1)^(n - i): num(s) of degree <= n under s = c (z-1)/(z+1),
// times (z + 1)^n.
Polynomial Bilinear(const Polynomial& p, int n, double c, const Polynomial& up,
                    const Polynomial& down) {
  Polynomial out;
  for (int i = 0; i <= p.degree(); ++i) {
    Polynomial term({p.coefficient(i) * std::pow(c, i)});
    for (int k = 0; k < i; ++k) term = term * up;
    for (int k = i; k < n; ++k) term = term * down;
    out = out + term;
  }
  return out;
}

TransferFunction FromDiscreteStateSpace(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                                        const Eigen::MatrixXd& c, const Eigen::MatrixXd& d,
                                        double ts) {
  StateSpace s{a, b, c, d, ts};
  return ToTransferFunction(s);
}

}  // namespace

DiscretizationMethod ParseDiscretizationMethod(const std::string& name) {
  if (name == "zoh") return DiscretizationMethod::kZoh;
  if (name == "foh") return DiscretizationMethod::kFoh;
  if (name == "tustin" || name == "bilinear") return DiscretizationMethod::kTustin;
  if (name == "backward_euler" || name == "euler") return DiscretizationMethod::kBackwardEuler;
  if (name == "matched") return DiscretizationMethod::kMatched;
  throw std::invalid_argument(fmt::format(
      "unknown discretization method \"{}\"; allowed: zoh, foh, tustin, backward_euler, matched",
      name));
}

TransferFunction C2d(const TransferFunction& g, double ts, DiscretizationMethod method,
                     double prewarp_rad_s) {
  if (g.is_discrete()) throw std::invalid_argument("c2d needs a continuous system");
  if (!(ts > 0.0) || !std::isfinite(ts))
    throw std::invalid_argument(fmt::format("sample time {:g} s must be > 0", ts));
  const StateSpace s = ToStateSpace(g);
  const int n = g.den().degree();
  switch (method) {
    case DiscretizationMethod::kZoh: {
      const ZeroOrderHold h = Discretize(s, ts);
      return FromDiscreteStateSpace(h.phi, h.gamma, s.c, s.d, ts);
    }
    case DiscretizationMethod::kFoh: {
      // exp([[A, B, 0], [0, 0, 1/T], [0, 0, 0]] T) = [[Phi, G1, G2], ...]; with xi = x - G2 u:
      // xi+ = Phi xi + (G1 + Phi G2 - G2) u,  y = C xi + (D + C G2) u.
      const Eigen::Index k = s.order();
      Eigen::MatrixXd m = Eigen::MatrixXd::Zero(k + 2, k + 2);
      m.topLeftCorner(k, k) = s.a * ts;
      m.block(0, k, k, 1) = s.b * ts;
      m(k, k + 1) = 1.0;
      const Eigen::MatrixXd e = m.exp();
      const Eigen::MatrixXd phi = e.topLeftCorner(k, k);
      const Eigen::MatrixXd g1 = e.block(0, k, k, 1), g2 = e.block(0, k + 1, k, 1);
      return FromDiscreteStateSpace(phi, g1 + phi * g2 - g2, s.c, s.d + s.c * g2, ts);
    }
    case DiscretizationMethod::kTustin: {
      double c = 2.0 / ts;
      if (prewarp_rad_s > 0.0) {
        if (prewarp_rad_s * ts >= M_PI)
          throw std::invalid_argument(fmt::format(
              "prewarp frequency {:g} rad/s must lie below the Nyquist frequency {:g} rad/s",
              prewarp_rad_s, M_PI / ts));
        c = prewarp_rad_s / std::tan(prewarp_rad_s * ts / 2.0);
      }
      const Polynomial up({1.0, -1.0}), down({1.0, 1.0});
      return TransferFunction(Bilinear(g.num(), n, c, up, down), Bilinear(g.den(), n, c, up, down),
                              ts)
          .Normalized();
    }
    case DiscretizationMethod::kBackwardEuler: {
      const Polynomial up({1.0, -1.0}), down({1.0, 0.0});
      return TransferFunction(Bilinear(g.num(), n, 1.0 / ts, up, down),
                              Bilinear(g.den(), n, 1.0 / ts, up, down), ts)
          .Normalized();
    }
    case DiscretizationMethod::kMatched: {
      const std::vector<Complex> zc = g.Zeros(), pc = g.Poles();
      std::vector<Complex> zeros, poles;
      for (const Complex& z : zc) zeros.push_back(std::exp(z * ts));
      for (const Complex& p : pc) poles.push_back(std::exp(p * ts));
      // Zeros at infinity go to z = -1, all but one (which keeps the one-sample delay).
      for (std::size_t i = zc.size() + 1; i < pc.size(); ++i) zeros.emplace_back(-1.0, 0.0);
      // Gain matched at DC, or on the real axis at s = 0.1 k / T when a root sits near s = 0.
      double sigma = 0.0;
      const auto near = [&](double at) {
        for (const auto* roots : {&zc, &pc})
          for (const Complex& r : *roots)
            if (std::abs(r - at) < 1.5e-8) return true;
        return false;
      };
      while (near(sigma)) sigma += 0.1 / ts;
      const TransferFunction shape(Polynomial::FromRoots(zeros), Polynomial::FromRoots(poles), ts);
      const double k = (g.Evaluate(sigma) / shape.Evaluate(std::exp(sigma * ts))).real();
      return TransferFunction(shape.num() * k, shape.den(), ts);
    }
  }
  throw std::invalid_argument("unknown discretization method");
}

TransferFunction D2cZoh(const TransferFunction& g) {
  if (!g.is_discrete()) throw std::invalid_argument("d2c needs a discrete system");
  for (const Complex& p : g.Poles())
    if (std::abs(p.imag()) < 1e-12 && p.real() <= 0.0)
      throw std::invalid_argument(fmt::format(
          "d2c (zoh): the pole at z = {:g} has no real logarithm (on the negative real axis or at "
          "zero)",
          p.real()));
  const StateSpace s = ToStateSpace(g);
  const Eigen::Index k = s.order();
  Eigen::MatrixXd m = Eigen::MatrixXd::Identity(k + 1, k + 1);
  m.topLeftCorner(k, k) = s.a;
  m.topRightCorner(k, 1) = s.b;
  const Eigen::MatrixXd l = m.log() / g.sample_time_s();
  StateSpace c{l.topLeftCorner(k, k), l.topRightCorner(k, 1), s.c, s.d, 0.0};
  return ToTransferFunction(c);
}

}  // namespace hydroservo
