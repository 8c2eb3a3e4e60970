#include "linear/frequency_response.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <utility>

namespace hydroservo {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kDegPerRad = 180.0 / M_PI;

// Angle of (e^{jwT} or jw) - r, continuous in w for a root off the axis (circle).
double RootAngle(const TransferFunction& g, double w, Complex r) {
  const Complex at = g.is_discrete() ? std::polar(1.0, w * g.sample_time_s()) : Complex(0.0, w);
  return std::arg(at - r);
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

namespace {

// p(jw) = re(w) + j im(w), both real polynomials in w: the terms c_k j^k w^k of even and odd k.
struct OnAxis {
  Polynomial re, im;
};
OnAxis AtJw(const Polynomial& p) {
  const int n = p.degree();
  std::vector<double> re(static_cast<std::size_t>(n) + 1, 0.0), im = re;
  for (int k = 0; k <= n; ++k) {
    const double sign = (k % 4 == 0 || k % 4 == 1) ? 1.0 : -1.0;  // j^k = sign * (1 or j)
    (k % 2 == 0 ? re : im)[static_cast<std::size_t>(n - k)] = sign * p.coefficient(k);
  }
  return {Polynomial(re), Polynomial(im)};
}

// q(w) = sum_k c_k w^(2k + odd) as the polynomial sum_k c_k x^k in x = w^2 (the other terms of q
// must be zero: q is even, or odd).
Polynomial InSquare(const Polynomial& q, int odd) {
  const int n = std::max(0, (q.degree() - odd) / 2);
  std::vector<double> c(static_cast<std::size_t>(n) + 1, 0.0);
  for (int k = 0; k <= n; ++k) c[static_cast<std::size_t>(n - k)] = q.coefficient(2 * k + odd);
  return Polynomial(c);
}

// The frequencies w > 0 with x = w^2 a real root of p: the candidates the polishing confirms.
std::vector<double> PositiveSquareRoots(const Polynomial& p) {
  std::vector<double> w;
  for (const Complex& x : p.Roots())
    if (x.real() > 0.0 && std::abs(x.imag()) <= 1e-3 * x.real()) w.push_back(std::sqrt(x.real()));
  return w;
}

// log L(jw) and its derivative in w, from the numerator and denominator and their derivatives.
struct LogResponse {
  Complex log_value, derivative;
};
class Loop {
 public:
  Loop(const Polynomial& num, const Polynomial& den)
      : num_(num), den_(den), dnum_(num.Derivative()), dden_(den.Derivative()) {}
  Complex At(double w) const { return num_(Complex(0.0, w)) / den_(Complex(0.0, w)); }
  // False at a zero or pole on the axis, where the phase has no value.
  bool Defined(double w) const { return !OnRoot(num_, w) && !OnRoot(den_, w); }
  LogResponse Log(double w) const {
    const Complex s(0.0, w), n = num_(s), d = den_(s);
    // d/dw log p(jw) = j p'(jw) / p(jw)
    return {std::log(n) - std::log(d), Complex(0.0, 1.0) * (dnum_(s) / n - dden_(s) / d)};
  }

 private:
  // |p(jw)| within rounding of zero, against the size of its terms.
  static bool OnRoot(const Polynomial& p, double w) {
    double size = 0.0;
    for (double c : p.coefficients()) size = size * w + std::abs(c);
    return std::abs(p(Complex(0.0, w))) <= 1e-10 * size;
  }
  const Polynomial &num_, &den_;
  Polynomial dnum_, dden_;
};

// A root of f near the candidate w0 (f returns the value and its derivative in w): Newton kept
// inside a bracket when a small interval around w0 brackets a sign change (a simple root), plain
// Newton otherwise (a double root, or a candidate off by more than the interval). Empty when
// Newton does not settle: the candidate was a near-real complex root, not a crossing.
template <class F>
std::optional<double> Polish(F f, double w0) {
  double lo = w0 * (1 - 1e-4), hi = w0 * (1 + 1e-4);
  const double f_lo = f(lo).first, f_hi = f(hi).first;
  const bool bracketed = (f_lo > 0) != (f_hi > 0);
  double w = w0, step = 0.0;
  for (int i = 0; i < 100; ++i) {
    const auto [v, dv] = f(w);
    if (v == 0.0) return w;
    double next = w - v / dv;
    if (bracketed) {
      if ((v > 0) == (f_lo > 0)) {
        lo = w;
      } else {
        hi = w;
      }
      if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);  // Newton left the bracket: bisect
    } else if (!(next > 0.5 * w && next < 2.0 * w)) {
      return std::nullopt;
    }
    step = std::abs(next - w);
    w = next;
    if (step <= 1e-14 * w) return w;
  }
  // Rounding can keep Newton from the last digits; it settled if its steps did.
  return bracketed || step <= 1e-9 * w ? std::optional<double>(w) : std::nullopt;
}

// Sorted, with the copies a double root or two candidates polished to one root removed.
std::vector<double> Distinct(std::vector<double> w) {
  std::sort(w.begin(), w.end());
  std::vector<double> out;
  for (double x : w)
    if (out.empty() || x - out.back() > 1e-9 * x) out.push_back(x);
  return out;
}

struct Crossings {
  std::vector<double> gain_rad_s, phase_rad_s;  // |L| = 1; L real and negative
};

// The crossings of num(jw) / den(jw) for w > 0 and at w = 0. |L|^2 = 1 is the polynomial
// |N(jw)|^2 - |D(jw)|^2 = 0, even in w; L is real where Im(N(jw) conj D(jw)) = 0, odd in w. Both
// are polynomials in x = w^2 whose real positive roots are every candidate; each is polished on
// log L itself, so the rounding of the expanded polynomials does not reach the result.
Crossings FindCrossings(const Polynomial& num, const Polynomial& den) {
  const OnAxis n = AtJw(num), d = AtJw(den);
  const Loop loop(num, den);
  Crossings c;
  std::vector<double> gain, phase;
  for (double w0 :
       PositiveSquareRoots(InSquare(n.re * n.re + n.im * n.im - d.re * d.re - d.im * d.im, 0))) {
    const auto magnitude = [&](double w) {
      const LogResponse l = loop.Log(w);
      return std::pair(l.log_value.real(), l.derivative.real());
    };
    if (const auto w = Polish(magnitude, w0)) gain.push_back(*w);
  }
  for (double w0 : PositiveSquareRoots(InSquare(n.im * d.re - n.re * d.im, 1))) {
    if (!loop.Defined(w0)) continue;
    const auto sine_of_phase = [&](double w) {  // sin(arg L), zero where L is real
      const LogResponse l = loop.Log(w);
      const double phase = l.log_value.imag();
      return std::pair(std::sin(phase), std::cos(phase) * l.derivative.imag());
    };
    const auto w = Polish(sine_of_phase, w0);
    if (w && loop.Defined(*w) && loop.At(*w).real() < 0.0) phase.push_back(*w);
  }
  // At w = 0, L is real: a phase crossover when it is finite and negative (L = 2 / (s - 1)).
  if (den.coefficient(0) != 0.0 && num.coefficient(0) / den.coefficient(0) < 0.0)
    phase.push_back(0.0);
  c.gain_rad_s = Distinct(gain);
  c.phase_rad_s = Distinct(phase);
  return c;
}

// sum_k c_k z^k with z = (1 + s) / (1 - s), times (1 - s)^n: on s = jv it is the discrete
// polynomial on the unit circle at z = e^{jwT}, v = tan(wT / 2). Each root at z = 1 is divided
// out first and mapped exactly, z - 1 = 2 s / (1 - s), not near s = 0 as rounding left it.
Polynomial Bilinear(const Polynomial& p, int n) {
  Polynomial rest = p, ones({1.0});
  while (rest.degree() > 0 && rest.VanishesAtOne()) {
    std::vector<double> quotient(static_cast<std::size_t>(rest.degree()));
    double carry = 0.0;  // synthetic division by (z - 1), the remainder (rounding) dropped
    for (std::size_t i = 0; i < quotient.size(); ++i) quotient[i] = carry += rest.coefficients()[i];
    rest = Polynomial(quotient);
    ones = ones * Polynomial({2.0, 0.0});
    --n;
  }
  const Polynomial plus({1.0, 1.0}), minus({-1.0, 1.0});
  Polynomial sum;
  for (int k = 0; k <= rest.degree(); ++k) {
    Polynomial term({rest.coefficient(k)});
    for (int i = 0; i < k; ++i) term = term * plus;
    for (int i = k; i < n; ++i) term = term * minus;
    sum = sum + term;
  }
  return ones * sum;
}

}  // namespace

Margins ComputeMargins(const TransferFunction& loop) {
  Margins m;
  if (loop.num().is_zero()) return m;
  Crossings c;
  if (loop.is_discrete()) {
    // L(e^{jwT}) = Lc(jv) exactly with v = tan(wT / 2): the crossings of Lc mapped back, and the
    // Nyquist frequency (v infinite), where L(-1) is real.
    const double t = loop.sample_time_s();
    const int n = loop.den().degree();
    c = FindCrossings(Bilinear(loop.num(), n), Bilinear(loop.den(), n));
    for (std::vector<double>* w : {&c.gain_rad_s, &c.phase_rad_s})
      for (double& v : *w) v = 2.0 * std::atan(v) / t;
    const double den_at_nyquist = loop.den()(-1.0);
    if (den_at_nyquist != 0.0 && loop.num()(-1.0) / den_at_nyquist < 0.0)
      c.phase_rad_s.push_back(M_PI / t);
  } else {
    c = FindCrossings(loop.num(), loop.den());
  }
  for (double wc : c.gain_rad_s) {
    const double pm = std::arg(loop.FrequencyResponse(wc)) * kDegPerRad + 180.0;
    const double wrapped = pm - 360.0 * std::floor((pm + 180.0) / 360.0);  // in [-180, 180)
    m.phase_margins_deg.push_back({wc, wrapped});
    const double positive = wrapped >= 0.0 ? wrapped : wrapped + 360.0;
    m.delay_margins_s.push_back(positive / kDegPerRad / wc);
  }
  for (double wp : c.phase_rad_s)
    m.gain_margins_db.push_back({wp, -20.0 * std::log10(std::abs(loop.FrequencyResponse(wp)))});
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
