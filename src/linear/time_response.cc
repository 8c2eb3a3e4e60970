#include "linear/time_response.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>
#include <unsupported/Eigen/MatrixFunctions>

#include "linear/balance.h"

namespace hydroservo {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Bisection for g(t) = 0 on [a, b] where g changes sign; to 1e-12 of the span's end.
template <class G>
double Bisect(G g, double a, double b) {
  double ga = g(a);
  const double tol = 1e-12 * std::max(1.0, std::abs(b));
  for (int i = 0; i < 200 && b - a > tol; ++i) {
    const double m = 0.5 * (a + b);
    const double gm = g(m);
    if ((gm > 0) == (ga > 0)) {
      a = m, ga = gm;
    } else {
      b = m;
    }
  }
  return 0.5 * (a + b);
}

double ImpulseValueAt(const StateSpace& s, double t_s) {
  const Eigen::MatrixXd e = (s.a * t_s).exp();
  return (s.c * e * s.b)(0, 0);
}

// The response of x' = A x + B u, y = C x + D u from rest to u held over each dt (or the
// discrete recursion for a discrete system).
TimeResponse Run(const StateSpace& s, const std::vector<double>& u, double dt_s, bool impulse) {
  TimeResponse r;
  const std::size_t n = u.size();
  r.t_s.resize(n);
  r.y.resize(n);
  Eigen::MatrixXd phi, gamma;
  if (s.sample_time_s > 0.0) {
    phi = s.a, gamma = s.b;
  } else {
    const ZeroOrderHold h = Discretize(s, dt_s);
    phi = h.phi, gamma = h.gamma;
  }
  Eigen::VectorXd x = Eigen::VectorXd::Zero(s.order());
  if (impulse && s.sample_time_s == 0.0) x = s.b.col(0);
  for (std::size_t k = 0; k < n; ++k) {
    r.t_s[k] = static_cast<double>(k) * dt_s;
    const double feedthrough = impulse && s.sample_time_s == 0.0 ? 0.0 : s.d(0, 0) * u[k];
    r.y[k] = (s.order() > 0 ? (s.c * x)(0, 0) : 0.0) + feedthrough;
    if (s.order() > 0) x = phi * x + gamma * (impulse && s.sample_time_s == 0.0 ? 0.0 : u[k]);
  }
  return r;
}

std::vector<double> Constant(int points, double value) {
  if (points < 2) throw std::invalid_argument("a time response needs at least 2 points");
  return std::vector<double>(static_cast<std::size_t>(points), value);
}

}  // namespace

ZeroOrderHold Discretize(const StateSpace& s, double dt_s) {
  const Eigen::Index n = s.order();
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(n + 1, n + 1);
  m.topLeftCorner(n, n) = s.a;
  m.topRightCorner(n, 1) = s.b;
  const Eigen::MatrixXd e = (m * dt_s).exp();
  return {e.topLeftCorner(n, n), e.topRightCorner(n, 1)};
}

double StepValueAt(const StateSpace& s, double t_s) {
  return (s.c * Discretize(s, t_s).gamma)(0, 0) + s.d(0, 0);
}

TimeResponse StepResponse(const TransferFunction& g, double t_final_s, int points) {
  const StateSpace s = Balanced(ToStateSpace(g));
  if (g.is_discrete()) {
    const int n = static_cast<int>(std::floor(t_final_s / g.sample_time_s())) + 1;
    return Run(s, Constant(std::max(n, 2), 1.0), g.sample_time_s(), false);
  }
  return Run(s, Constant(points, 1.0), t_final_s / (points - 1), false);
}

TimeResponse ImpulseResponse(const TransferFunction& g, double t_final_s, int points) {
  const StateSpace s = Balanced(ToStateSpace(g));
  if (g.is_discrete()) {
    const int n = std::max(2, static_cast<int>(std::floor(t_final_s / g.sample_time_s())) + 1);
    std::vector<double> u(static_cast<std::size_t>(n), 0.0);
    u[0] = 1.0;
    return Run(s, u, g.sample_time_s(), false);
  }
  return Run(s, Constant(points, 0.0), t_final_s / (points - 1), true);
}

TimeResponse ForcedResponse(const TransferFunction& g, const std::vector<double>& u, double dt_s) {
  if (g.is_discrete() && std::abs(dt_s - g.sample_time_s()) > 1e-12 * dt_s)
    throw std::invalid_argument(
        fmt::format("input sampled every {:g} s does not match the system's sample time {:g} s",
                    dt_s, g.sample_time_s()));
  return Run(Balanced(ToStateSpace(g)), u, dt_s, false);
}

double DefaultFinalTime(const TransferFunction& g) {
  std::vector<Complex> poles = g.Poles();
  if (g.is_discrete())  // in continuous-time terms: s = ln(z) / T
    for (Complex& p : poles) p = std::log(p == 0.0 ? Complex(1e-300) : p) / g.sample_time_s();
  double fastest = 0.0, slowest_decay = std::numeric_limits<double>::infinity(), slowest_turn = 0;
  for (const Complex& p : poles) fastest = std::max(fastest, std::abs(p));
  for (const Complex& p : poles) {
    if (std::abs(p.real()) <= 1e-12 * fastest) continue;
    if (std::abs(p.real()) < slowest_decay) {
      slowest_decay = std::abs(p.real());
      slowest_turn = std::abs(p.imag());
    }
  }
  if (std::isinf(slowest_decay)) return 10.0;
  double t = 7.0 / slowest_decay;
  if (slowest_turn > 0.0) t = std::max(t, 10.0 * 2.0 * M_PI / slowest_turn);
  return g.IsStable() ? t : std::min(t, 10.0);
}

StepInfo ComputeStepInfo(const TransferFunction& g, const StepInfoOptions& o) {
  StepInfo info;
  if (!g.IsStable()) {
    info.steady_state = info.rise_time_s = info.settling_time_s = info.overshoot_percent = kNaN;
    info.undershoot_percent = info.peak = info.peak_time_s = kNaN;
    info.settling_min = info.settling_max = kNaN;
    return info;
  }
  info.bounded = true;
  const StateSpace s = Balanced(ToStateSpace(g));
  // A discrete system's response has a sample per period: at most two million, as below.
  const double t_final = g.is_discrete() ? std::min(DefaultFinalTime(g), 2e6 * g.sample_time_s())
                                         : DefaultFinalTime(g);
  double fastest = 0.0;
  for (const Complex& p : g.Poles()) fastest = std::max(fastest, std::abs(p));
  // Twenty samples per radian of the fastest pole, at most two million: crossings are bracketed,
  // then refined on the exact response.
  const int points =
      g.is_discrete() ? 0 : static_cast<int>(std::clamp(t_final * fastest * 20.0, 2000.0, 2e6));
  const TimeResponse r = StepResponse(g, t_final, points);
  const bool exact = !g.is_discrete();
  const auto y_at = [&](double t) { return StepValueAt(s, t); };
  const double yf = g.DcGain();
  const double y0 = r.y.front();
  const double change = yf - y0;
  info.steady_state = yf;
  const double dir = change >= 0 ? 1.0 : -1.0;

  // Refines a crossing of `level` between samples i-1 and i.
  const auto crossing = [&](std::size_t i, double level) {
    if (i == 0) return r.t_s[0];
    if (!exact) {
      const double a = r.y[i - 1], b = r.y[i];
      return r.t_s[i - 1] + (level - a) / (b - a) * (r.t_s[i] - r.t_s[i - 1]);
    }
    return Bisect([&](double t) { return y_at(t) - level; }, r.t_s[i - 1], r.t_s[i]);
  };

  // Rise time.
  std::optional<double> t_low, t_high;
  std::size_t i_high = r.y.size() - 1;
  for (std::size_t i = 0; i < r.y.size() && !t_high; ++i) {
    const double progress = change == 0.0 ? 1.0 : (r.y[i] - y0) / change;
    if (!t_low && progress >= o.rise_low) t_low = crossing(i, y0 + o.rise_low * change);
    if (!t_high && progress >= o.rise_high) {
      t_high = crossing(i, y0 + o.rise_high * change);
      i_high = i;
    }
  }
  info.rise_time_s = t_low && t_high ? *t_high - *t_low : kNaN;

  // Peak of |y| and the extremes after the rise.
  std::size_t i_peak = 0;
  for (std::size_t i = 0; i < r.y.size(); ++i)
    if (std::abs(r.y[i]) > std::abs(r.y[i_peak])) i_peak = i;
  info.peak_time_s = r.t_s[i_peak];
  info.peak = std::abs(r.y[i_peak]);
  if (exact && i_peak > 0 && i_peak + 1 < r.y.size()) {
    const auto slope = [&](double t) { return ImpulseValueAt(s, t); };
    const double a = r.t_s[i_peak - 1], b = r.t_s[i_peak + 1];
    if ((slope(a) > 0) != (slope(b) > 0)) {
      info.peak_time_s = Bisect(slope, a, b);
      info.peak = std::abs(y_at(info.peak_time_s));
    }
  }
  // The response is exact for all t >= 0, not just the window: when |y| stays below |y_final| in
  // the window, the supremum of |y| is |y_final|, approached as t -> infinity and never reached.
  // The window's last sample would be a peak of the grid's making (0.9989 at 0.70 s for the
  // paper's monotone loop).
  const bool peak_at_infinity = std::abs(yf) > info.peak;
  info.settling_min = info.settling_max = r.y[i_high];
  for (std::size_t i = i_high; i < r.y.size(); ++i) {
    info.settling_min = std::min(info.settling_min, r.y[i]);
    info.settling_max = std::max(info.settling_max, r.y[i]);
  }
  if (i_peak >= i_high) {
    info.settling_max = std::max(info.settling_max, dir * info.peak);
    info.settling_min = std::min(info.settling_min, dir * info.peak);
  }
  double extreme = y0, lowest = y0;
  for (double y : r.y) {
    extreme = std::max(extreme, dir * y);
    lowest = std::min(lowest, dir * y);
  }
  if (exact && i_peak > 0) extreme = std::max(extreme, info.peak);
  info.overshoot_percent =
      change == 0.0 ? 0.0 : std::max(0.0, 100.0 * (extreme - dir * yf) / std::abs(change));
  info.undershoot_percent =
      change == 0.0 ? 0.0 : std::max(0.0, 100.0 * (dir * y0 - lowest) / std::abs(change));
  if (peak_at_infinity) {
    info.peak = std::abs(yf);
    info.peak_time_s = std::numeric_limits<double>::infinity();
  }

  // Settling: the error stays below threshold * its peak from the last crossing on.
  double error_peak = 0.0;
  for (double y : r.y) error_peak = std::max(error_peak, std::abs(y - yf));
  const double band = o.settling_threshold * error_peak;
  std::size_t last_out = r.y.size();
  for (std::size_t i = r.y.size(); i-- > 0;)
    if (std::abs(r.y[i] - yf) > band) {
      last_out = i;
      break;
    }
  if (last_out == r.y.size()) {
    info.settling_time_s = 0.0;
  } else if (last_out + 1 < r.y.size()) {
    const double edge = r.y[last_out] > yf ? yf + band : yf - band;
    info.settling_time_s = crossing(last_out + 1, edge);
  } else {
    info.settling_time_s = kNaN;  // not settled within the final time
  }
  return info;
}

}  // namespace hydroservo
