#include "identification/frf_estimate.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>
#include <unsupported/Eigen/FFT>

namespace hydroservo {
namespace {

using Complex = std::complex<double>;

// (2 / T) * integral of x(t) e^{-j w t} over [t_a, t_b] by the trapezoid rule (spectrally
// accurate for whole periods of a periodic signal), x interpolated linearly at t_a.
Complex Coefficient(const std::vector<double>& t, const std::vector<double>& x, std::size_t first,
                    double t_a, double w) {
  Complex sum = 0.0;
  const auto term = [&](double ti, double xi) { return xi * std::polar(1.0, -w * ti); };
  // The partial interval [t_a, t[first]].
  double x_a = x[first];
  if (first > 0 && t[first] > t_a) {
    const double f = (t_a - t[first - 1]) / (t[first] - t[first - 1]);
    x_a = x[first - 1] + f * (x[first] - x[first - 1]);
    sum += 0.5 * (t[first] - t_a) * (term(t_a, x_a) + term(t[first], x[first]));
  }
  for (std::size_t i = first + 1; i < t.size(); ++i)
    sum += 0.5 * (t[i] - t[i - 1]) * (term(t[i - 1], x[i - 1]) + term(t[i], x[i]));
  return 2.0 * sum / (t.back() - t_a);
}

// The correlation window: whole periods of f_hz ending at the record's end, after skip_s.
struct Window {
  std::size_t first;
  double t_a;
};

Window WholePeriods(const IoRecord& r, double f_hz, double skip_s) {
  const double period = 1.0 / f_hz;
  const double span = r.t_s.back() - std::max(skip_s, r.t_s.front());
  const double periods = std::floor(span / period * (1 + 1e-9));
  if (periods < 1)
    throw std::invalid_argument(fmt::format(
        "{}: less than one period of {:g} Hz after the first {:g} s", r.name, f_hz, skip_s));
  const double t_a = r.t_s.back() - periods * period;
  const std::size_t first = static_cast<std::size_t>(
      std::lower_bound(r.t_s.begin(), r.t_s.end(), t_a - 1e-12 * period) - r.t_s.begin());
  return {first, t_a};
}

}  // namespace

std::vector<double> ExcitedFrequencies(const IoRecord& r, double skip_s, double threshold) {
  // The input on a uniform grid of the mean step, from skip_s on.
  const auto start = std::lower_bound(r.t_s.begin(), r.t_s.end(), skip_s);
  const std::size_t first = static_cast<std::size_t>(start - r.t_s.begin());
  if (r.t_s.size() - first < 8) return {};
  const std::size_t n = r.t_s.size() - first;
  const double dt = (r.t_s.back() - r.t_s[first]) / static_cast<double>(n - 1);
  std::vector<double> u(n);
  double mean = 0.0;
  for (std::size_t k = 0, j = first; k < n; ++k) {
    const double t = r.t_s[first] + static_cast<double>(k) * dt;
    while (j + 1 < r.t_s.size() && r.t_s[j + 1] < t) ++j;
    const double f = j + 1 < r.t_s.size() ? (t - r.t_s[j]) / (r.t_s[j + 1] - r.t_s[j]) : 0.0;
    u[k] = r.u[j] + std::clamp(f, 0.0, 1.0) * ((j + 1 < r.u.size() ? r.u[j + 1] : r.u[j]) - r.u[j]);
    mean += u[k];
  }
  mean /= static_cast<double>(n);
  for (double& v : u) v -= mean;
  Eigen::FFT<double> fft;
  std::vector<Complex> spectrum;
  fft.fwd(spectrum, u);
  const std::size_t bins = n / 2;
  std::vector<double> mag(bins + 1);
  for (std::size_t k = 0; k <= bins; ++k) mag[k] = std::abs(spectrum[k]);
  const double strongest = *std::max_element(mag.begin() + 1, mag.end());
  std::vector<double> lines;
  for (std::size_t k = 1; k < bins; ++k) {
    if (mag[k] < threshold * strongest || mag[k] < mag[k - 1] || mag[k] < mag[k + 1]) continue;
    // Parabolic interpolation of the peak between bins.
    const double a = mag[k - 1], b = mag[k], c = mag[k + 1];
    const double denom = a - 2 * b + c;
    const double offset = denom != 0.0 ? 0.5 * (a - c) / denom : 0.0;
    lines.push_back((static_cast<double>(k) + offset) / (static_cast<double>(n) * dt));
  }
  // A bin is 1 / (n dt) wide. The peak of the Hann-tapered spectrum, smooth in f, pins the line
  // far closer: a golden-section search within a bin of the parabolic guess.
  const double bin_hz = 1.0 / (static_cast<double>(n) * dt);
  const auto strength = [&](double hz) {
    Complex sum = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
      const double taper = 0.5 - 0.5 * std::cos(2.0 * std::numbers::pi * k / (n - 1));
      sum += taper * u[k] * std::polar(1.0, -2.0 * std::numbers::pi * hz * k * dt);
    }
    return std::abs(sum);
  };
  for (double& f : lines) {
    double a = f - bin_hz, b = f + bin_hz;
    constexpr double kGolden = 0.6180339887498949;
    double c = b - kGolden * (b - a), d = a + kGolden * (b - a);
    double fc = strength(c), fd = strength(d);
    for (int i = 0; i < 40; ++i) {
      if (fc > fd) {
        b = d, d = c, fd = fc;
        c = b - kGolden * (b - a), fc = strength(c);
      } else {
        a = c, c = d, fc = fd;
        d = a + kGolden * (b - a), fd = strength(d);
      }
    }
    f = 0.5 * (a + b);
  }
  return lines;
}

FrfPoint EstimateAt(const IoRecord& r, double f_hz, double skip_s) {
  const auto [first, t_a] = WholePeriods(r, f_hz, skip_s);
  const double w = 2.0 * std::numbers::pi * f_hz;
  const Complex u1 = Coefficient(r.t_s, r.u, first, t_a, w);
  const Complex y1 = Coefficient(r.t_s, r.y, first, t_a, w);
  double harmonics = 0.0;
  for (int h = 2; h <= 5; ++h) harmonics += std::norm(Coefficient(r.t_s, r.y, first, t_a, h * w));
  return {w, y1 / u1, 100.0 * std::sqrt(harmonics) / std::abs(y1)};
}

std::vector<FrfPoint> EstimateFrf(const IoRecord& r, double skip_s) {
  std::vector<FrfPoint> points;
  for (double f : ExcitedFrequencies(r, skip_s)) points.push_back(EstimateAt(r, f, skip_s));
  return points;
}

}  // namespace hydroservo
