#include "linear/frequency_response.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace hydroservo {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kDegPerRad = 180.0 / M_PI;

// Angle of (e^{jwT} or jw) - r, continuous in w for a root off the axis (circle).
double RootAngle(const TransferFunction& g, double w, Complex r) {
  const Complex at = g.is_discrete() ? std::polar(1.0, w * g.sample_time_s()) : Complex(0.0, w);
  return std::arg(at - r);
}

template <class F>
double Bisect(F f, double a, double b) {
  double fa = f(a);
  for (int i = 0; i < 200 && (b - a) > 1e-12 * b; ++i) {
    const double m = std::sqrt(a * b);  // geometric: frequencies span decades
    const double fm = f(m);
    if ((fm > 0) == (fa > 0)) {
      a = m, fa = fm;
    } else {
      b = m;
    }
  }
  return std::sqrt(a * b);
}

}  // namespace

std::vector<double> LogSpace(double w_min, double w_max, int points) {
  if (!(w_min > 0.0) || !(w_max > w_min) || points < 2)
    throw std::invalid_argument("a frequency grid needs 0 < w_min < w_max and at least 2 points");
  std::vector<double> w(static_cast<std::size_t>(points));
  const double a = std::log10(w_min), b = std::log10(w_max);
  for (int i = 0; i < points; ++i)
    w[static_cast<std::size_t>(i)] = std::pow(10.0, a + (b - a) * i / (points - 1));
  w.front() = w_min;
  w.back() = w_max;
  return w;
}

namespace {

// The phase of g as the sum of the angles of its gain, zeros and poles (roots found once).
class Phase {
 public:
  explicit Phase(const TransferFunction& g)
      : g_(g),
        zeros_(g.Zeros()),
        poles_(g.Poles()),
        base_(g.num().leading() / g.den().leading() < 0 ? M_PI : 0.0) {}
  double Deg(double w) const {
    if (g_.num().is_zero()) return 0.0;
    double phase = base_;
    for (const Complex& z : zeros_) phase += RootAngle(g_, w, z);
    for (const Complex& p : poles_) phase -= RootAngle(g_, w, p);
    return phase * kDegPerRad;
  }

 private:
  const TransferFunction& g_;
  std::vector<Complex> zeros_, poles_;
  double base_;
};

}  // namespace

double PhaseDeg(const TransferFunction& g, double w) { return Phase(g).Deg(w); }

std::vector<BodePoint> Bode(const TransferFunction& g, const std::vector<double>& w_rad_s) {
  const Phase phase(g);
  std::vector<BodePoint> out;
  out.reserve(w_rad_s.size());
  for (double w : w_rad_s) {
    const double mag = std::abs(g.FrequencyResponse(w));
    out.push_back({w, mag, 20.0 * std::log10(mag), phase.Deg(w)});
  }
  return out;
}

std::vector<double> DefaultFrequencies(const TransferFunction& g, int points) {
  double lo = kInf, hi = 0.0;
  std::vector<Complex> roots = g.Poles();
  for (const Complex& z : g.Zeros()) roots.push_back(z);
  for (Complex r : roots) {
    if (g.is_discrete()) r = std::log(r == 0.0 ? Complex(1e-300) : r) / g.sample_time_s();
    const double m = std::abs(r);
    if (m > 1e-12) lo = std::min(lo, m), hi = std::max(hi, m);
  }
  if (hi == 0.0) lo = hi = 1.0;
  double w_max = 1e2 * hi;
  if (g.is_discrete()) w_max = std::min(w_max, M_PI / g.sample_time_s() * (1 - 1e-9));
  return LogSpace(std::min(1e-2 * lo, w_max / 10), w_max, points);
}

Margins ComputeMargins(const TransferFunction& loop) {
  Margins m;
  const std::vector<double> w = DefaultFrequencies(loop, 20000);
  const std::vector<BodePoint> b = Bode(loop, w);
  const auto log_gain = [&](double x) { return std::log(std::abs(loop.FrequencyResponse(x))); };
  // Phase crossovers: where (phase + 180) / 360 passes an integer.
  const Phase phase(loop);
  const auto turns = [&](double x) { return (phase.Deg(x) + 180.0) / 360.0; };
  for (std::size_t i = 1; i < b.size(); ++i) {
    const double g0 = std::log(b[i - 1].magnitude), g1 = std::log(b[i].magnitude);
    if ((g0 > 0) != (g1 > 0)) {
      const double wc = Bisect(log_gain, w[i - 1], w[i]);
      const double pm = phase.Deg(wc) + 180.0;
      const double wrapped = pm - 360.0 * std::floor((pm + 180.0) / 360.0);  // in [-180, 180)
      m.phase_margins_deg.push_back({wc, wrapped});
      const double positive = wrapped >= 0.0 ? wrapped : wrapped + 360.0;
      m.delay_margins_s.push_back(positive / kDegPerRad / wc);
    }
    const double t0 = (b[i - 1].phase_deg + 180.0) / 360.0, t1 = (b[i].phase_deg + 180.0) / 360.0;
    if (std::floor(t0) != std::floor(t1)) {
      const double k = std::max(std::floor(t0), std::floor(t1));
      const double wp = Bisect([&](double x) { return turns(x) - k; }, w[i - 1], w[i]);
      m.gain_margins_db.push_back({wp, -20.0 * std::log10(std::abs(loop.FrequencyResponse(wp)))});
    }
  }
  return m;
}

namespace {

const Crossing* Smallest(const std::vector<Crossing>& c) {
  const Crossing* best = nullptr;
  for (const Crossing& x : c)
    if (!best || std::abs(x.margin) < std::abs(best->margin)) best = &x;
  return best;
}

}  // namespace

double Margins::gain_margin_db() const {
  const Crossing* c = Smallest(gain_margins_db);
  return c ? c->margin : kInf;
}
double Margins::phase_crossover_rad_s() const {
  const Crossing* c = Smallest(gain_margins_db);
  return c ? c->frequency_rad_s : std::numeric_limits<double>::quiet_NaN();
}
double Margins::phase_margin_deg() const {
  const Crossing* c = Smallest(phase_margins_deg);
  return c ? c->margin : kInf;
}
double Margins::gain_crossover_rad_s() const {
  const Crossing* c = Smallest(phase_margins_deg);
  return c ? c->frequency_rad_s : std::numeric_limits<double>::quiet_NaN();
}
double Margins::delay_margin_s() const {
  double best = kInf;
  for (double d : delay_margins_s) best = std::min(best, d);
  return best;
}

}  // namespace hydroservo
