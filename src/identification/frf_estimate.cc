#include "identification/frf_estimate.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>
#include <unsupported/Eigen/FFT>

namespace hydroservo {
namespace {

// The minimum of a unimodal f on [a, b] by golden-section search, `iterations` shrinks of 0.618.
template <class F>
double GoldenSectionMinimum(F f, double a, double b, int iterations) {
  constexpr double kGolden = 0.6180339887498949;
  double c = b - kGolden * (b - a), d = a + kGolden * (b - a);
  double fc = f(c), fd = f(d);
  for (int i = 0; i < iterations; ++i) {
    if (fc < fd) {
      b = d, d = c, fd = fc;
      c = b - kGolden * (b - a), fc = f(c);
    } else {
      a = c, c = d, fc = fd;
      d = a + kGolden * (b - a), fd = f(d);
    }
  }
  return 0.5 * (a + b);
}

using Complex = std::complex<double>;

// x at time t, linearly interpolated; t within the record.
double At(const std::vector<double>& t, const std::vector<double>& x, double time) {
  const auto hi = std::lower_bound(t.begin(), t.end(), time);
  if (hi == t.begin()) return x.front();
  if (hi == t.end()) return x.back();
  const auto i = static_cast<std::size_t>(hi - t.begin());
  const double f = (time - t[i - 1]) / (t[i] - t[i - 1]);
  return x[i - 1] + f * (x[i] - x[i - 1]);
}

// (2 / T) * integral of x(t) e^{-j w t} over [t_a, t_b] by the trapezoid rule (spectrally
// accurate for whole periods of a periodic signal), x interpolated linearly at the ends.
Complex Coefficient(const std::vector<double>& t, const std::vector<double>& x, double t_a,
                    double t_b, double w) {
  const auto term = [&](double ti, double xi) { return xi * std::polar(1.0, -w * ti); };
  auto i = static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), t_a) - t.begin());
  Complex sum = 0.0;
  double t_prev = t_a, x_prev = At(t, x, t_a);
  for (; i < t.size() && t[i] < t_b; ++i) {
    if (t[i] > t_prev) sum += 0.5 * (t[i] - t_prev) * (term(t_prev, x_prev) + term(t[i], x[i]));
    t_prev = t[i], x_prev = x[i];
  }
  const double x_b = At(t, x, t_b);
  if (t_b > t_prev) sum += 0.5 * (t_b - t_prev) * (term(t_prev, x_prev) + term(t_b, x_b));
  return 2.0 * sum / (t_b - t_a);
}

// The mean of x over [t_a, t_b] by the trapezoid rule.
double Mean(const std::vector<double>& t, const std::vector<double>& x, double t_a, double t_b) {
  return 0.5 * Coefficient(t, x, t_a, t_b, 0.0).real();
}

// x less its drift over `periods` periods from t_a: the slope between the means of the first and
// the last period, which a periodic signal does not have. Unchanged with one period.
std::vector<double> LessDrift(const std::vector<double>& t, const std::vector<double>& x,
                              double t_a, double period, int periods) {
  if (periods < 2) return x;
  const double first = Mean(t, x, t_a, t_a + period);
  const double last = Mean(t, x, t_a + (periods - 1) * period, t_a + periods * period);
  const double slope = (last - first) / ((periods - 1) * period);
  std::vector<double> out(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) out[i] = x[i] - slope * (t[i] - t_a);
  return out;
}

// The correlation window: whole periods of `period` ending at the record's end, after skip_s.
struct Window {
  double t_a;
  int periods;
};

Window WholePeriods(const IoRecord& r, double period, double skip_s) {
  const double span = r.t_s.back() - std::max(skip_s, r.t_s.front());
  const double periods = std::floor(span / period * (1 + 1e-9));
  if (periods < 1)
    throw std::invalid_argument(
        fmt::format("{}: less than one period of {:g} Hz after the first {:g} s", r.name,
                    1.0 / period, skip_s));
  return {r.t_s.back() - periods * period, static_cast<int>(periods)};
}

// How far the input is from repeating with `period` over the window: the mean square of
// u(t) - u(t - period) over the last period, relative to the input's spread. Infinite when the
// window holds fewer than two periods: nothing to compare.
double RepeatError(const IoRecord& r, const Window& win, double period) {
  if (win.periods < 2) return std::numeric_limits<double>::infinity();
  const double t_b = r.t_s.back();
  double diff = 0.0, spread = 0.0, mean = Mean(r.t_s, r.u, win.t_a, t_b);
  for (std::size_t i = 0; i < r.t_s.size(); ++i) {
    if (r.t_s[i] < t_b - period) continue;
    const double d = r.u[i] - At(r.t_s, r.u, r.t_s[i] - period);
    diff += d * d;
    spread += (r.u[i] - mean) * (r.u[i] - mean);
  }
  return spread > 0.0 ? diff / spread : 0.0;
}

// An input repeats when the difference is within what white noise of 10 % of its RMS gives (the
// difference of two periods' noise, 2 sigma^2): a rig logs its command with noise (0.5 to 2 %
// of the RMS gives 5e-5 to 8e-4), while an input that does not repeat (a step's hold, a sweep,
// a random log) differs from itself a period on by about its whole spread (near 1 to 2).
constexpr double kRepeatTolerance = 2.0 * 0.1 * 0.1;

// The period of lines near k f0: f0 by least squares over all lines f_i = k_i f0, so every
// line's refinement counts; then, as the lines of a short record are refined only to a fraction
// of its bin, the T that makes u(t) - u(t - T) smallest (golden section within a quarter period
// of the highest line, closer than the next local minimum); and a whole number of samples when
// that repeats as well (a generated excitation's period mostly is). As well, for a noisy input,
// is within 4/3: the shifted input interpolated between samples averages its noise, which at
// half a sample leaves 3/4 of the difference's noise power, so the noise alone pulls the
// minimum between samples.
double RefinePeriod(const IoRecord& r, const std::vector<double>& excited_hz, double f0,
                    double skip_s) {
  double sum_kf = 0.0, sum_kk = 0.0;
  for (double f : excited_hz) {
    const double k = std::round(f / f0);
    sum_kf += k * f, sum_kk += k * k;
  }
  const double f_max = *std::max_element(excited_hz.begin(), excited_hz.end());
  const double span_s = r.t_s.back() - std::max(skip_s, r.t_s.front());
  const auto error = [&](double p) {
    // A trial period longer than the record has nothing to repeat with (one-period records).
    if (std::floor(span_s / p * (1 + 1e-9)) < 1) return std::numeric_limits<double>::infinity();
    return RepeatError(r, WholePeriods(r, p, skip_s), p);
  };
  double period = sum_kk / sum_kf;
  if (!std::isfinite(error(period + 0.25 / f_max))) return period;
  period = GoldenSectionMinimum(error, period - 0.25 / f_max, period + 0.25 / f_max, 60);
  if (IsUniform(r)) {
    const double dt = (r.t_s.back() - r.t_s.front()) / static_cast<double>(r.t_s.size() - 1);
    const double whole = std::max(1.0, std::round(period / dt)) * dt;
    if (error(whole) <= 4.0 / 3.0 * error(period)) period = whole;
  }
  return period;
}

// Eigen's FFT (kissfft) runs a generic butterfly of p operations a sample for each prime factor p
// of the length above 5: a broadband record of 1e7 - 2000 samples (a factor 4999) took 250 s of
// CPU where 1e6 - 2000 (499) took 0.8 s. A length with a factor above kCheapPrime is cut to the
// longest one below it made of 2, 3, 5 and 7 (at most some 0.4 % shorter near 1e7 samples): the
// spectrum's peaks are the lines' first guesses, refined on the whole record.
constexpr std::size_t kCheapPrime = 500;

std::size_t LargestPrimeFactor(std::size_t n) {
  std::size_t largest = 1;
  for (std::size_t p = 2; p * p <= n; ++p)
    while (n % p == 0) n /= p, largest = p;
  return std::max(largest, n);
}

std::size_t FftLength(std::size_t n) {
  if (LargestPrimeFactor(n) <= kCheapPrime) return n;
  std::size_t best = 1;
  for (std::size_t a = 1; a <= n; a *= 2)
    for (std::size_t b = a; b <= n; b *= 3)
      for (std::size_t c = b; c <= n; c *= 5)
        for (std::size_t d = c; d <= n; d *= 7) best = std::max(best, d);
  return best;
}

}  // namespace

std::vector<double> ExcitedFrequencies(const IoRecord& r, double skip_s, double threshold,
                                       std::size_t refine_at_most) {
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
  const std::size_t n_fft = FftLength(n);
  Eigen::FFT<double> fft;
  std::vector<Complex> spectrum(n_fft);
  fft.fwd(spectrum.data(), u.data(), static_cast<Eigen::Index>(n_fft));
  const std::size_t bins = n_fft / 2;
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
    lines.push_back((static_cast<double>(k) + offset) / (static_cast<double>(n_fft) * dt));
  }
  if (lines.size() > refine_at_most) return lines;
  // A bin is 1 / (n dt) wide. The peak of the Hann-tapered spectrum, smooth in f, pins the line
  // far closer: a golden-section search within a bin of the parabolic guess.
  const double bin_hz = 1.0 / (static_cast<double>(n_fft) * dt);
  std::vector<double> tapered(n);
  for (std::size_t k = 0; k < n; ++k)
    tapered[k] = (0.5 - 0.5 * std::cos(2.0 * std::numbers::pi * k / (n - 1))) * u[k];
  // e^{-j w k dt} for k = kBlock a + b as the block's start times the offset's phasor, each
  // exact (to rounding): one complex product a sample rather than a sine and a cosine, which
  // made a chirp's hundreds of lines cost a minute on a 200,000-sample record. Four partial sums
  // a block, so that the products run side by side.
  constexpr std::size_t kBlock = 512, kLanes = 4;
  std::vector<double> offset_re(kBlock), offset_im(kBlock);
  const auto strength = [&](double hz) {
    const double w_dt = -2.0 * std::numbers::pi * hz * dt;
    for (std::size_t b = 0; b < std::min(kBlock, n); ++b) {
      const Complex p = std::polar(1.0, w_dt * static_cast<double>(b));
      offset_re[b] = p.real(), offset_im[b] = p.imag();
    }
    Complex sum = 0.0;
    for (std::size_t a = 0; a < n; a += kBlock) {
      double re[kLanes] = {}, im[kLanes] = {};
      const std::size_t end = std::min(n - a, kBlock);
      const double* x = tapered.data() + a;
      std::size_t b = 0;
      for (; b + kLanes <= end; b += kLanes)
        for (std::size_t l = 0; l < kLanes; ++l) {
          re[l] += x[b + l] * offset_re[b + l];
          im[l] += x[b + l] * offset_im[b + l];
        }
      for (; b < end; ++b) re[0] += x[b] * offset_re[b], im[0] += x[b] * offset_im[b];
      sum += std::polar(1.0, w_dt * static_cast<double>(a)) *
             Complex((re[0] + re[1]) + (re[2] + re[3]), (im[0] + im[1]) + (im[2] + im[3]));
    }
    return std::abs(sum);
  };
  for (double& f : lines) {
    f = GoldenSectionMinimum([&](double x) { return -strength(x); }, f - bin_hz, f + bin_hz, 40);
  }
  return lines;
}

double NyquistHz(const IoRecord& r) {
  double longest = 0.0;
  for (std::size_t i = 1; i < r.t_s.size(); ++i)
    longest = std::max(longest, r.t_s[i] - r.t_s[i - 1]);
  return longest > 0.0 ? 0.5 / longest : 0.0;
}

void CheckEstimable(const IoRecord& r, double f_hz, double skip_s, double nyquist) {
  if (!(f_hz < nyquist))
    throw std::invalid_argument(fmt::format(
        "{}: {:g} Hz is not below the record's Nyquist frequency {:g} Hz (half its sample rate)",
        r.name, f_hz, nyquist));
  WholePeriods(r, 1.0 / f_hz, skip_s);
}

FrfPoint EstimateAt(const IoRecord& r, double f_hz, double skip_s) {
  CheckEstimable(r, f_hz, skip_s, NyquistHz(r));
  const double period = 1.0 / f_hz;
  const Window win = WholePeriods(r, period, skip_s);
  const double w = 2.0 * std::numbers::pi * f_hz;
  const double t_b = r.t_s.back();
  const Complex u1 = Coefficient(r.t_s, r.u, win.t_a, t_b, w);
  const Complex y1 =
      Coefficient(r.t_s, LessDrift(r.t_s, r.y, win.t_a, period, win.periods), win.t_a, t_b, w);
  return {w, y1 / u1, std::nan("")};
}

Linearity AnalyzeLinearity(const IoRecord& r, const std::vector<double>& excited_hz,
                           double skip_s) {
  Linearity out;
  if (excited_hz.empty()) {
    out.why_undefined = "no excited lines";
    return out;
  }
  // The period: the shortest 1 / f0 whose lines k f0 hold every excited line (f0 = f_min / k for
  // k = 1, 2, ...), refined; it counts when the input repeats with it (or the record holds one).
  const double f_min = *std::min_element(excited_hz.begin(), excited_hz.end());
  const double span = r.t_s.back() - std::max(skip_s, r.t_s.front());
  double period = 0.0;
  for (int k = 1; k <= 1000 && k / f_min <= span * (1 + 1e-9); ++k) {
    const double candidate = f_min / k;
    const bool on_grid = std::all_of(excited_hz.begin(), excited_hz.end(), [&](double f) {
      return std::abs(f / candidate - std::round(f / candidate)) < 0.1;
    });
    if (!on_grid) continue;
    // With one period only, the grid decides: nothing to compare it with.
    const double refined = RefinePeriod(r, excited_hz, candidate, skip_s);
    const Window w = WholePeriods(r, refined, skip_s);
    if (w.periods < 2 || RepeatError(r, w, refined) <= kRepeatTolerance) period = refined;
    break;
  }
  if (period == 0.0) {
    out.why_undefined = "the input is not periodic over the record (a step, a log or a chirp)";
    return out;
  }
  const double f0 = 1.0 / period;
  const double f_max = *std::max_element(excited_hz.begin(), excited_hz.end());
  const Window win = WholePeriods(r, period, skip_s);
  out.period_s = period;
  out.periods = win.periods;
  const std::vector<double> y = LessDrift(r.t_s, r.y, win.t_a, period, win.periods);
  const int k_max = static_cast<int>(
      std::min(std::floor(5.0 * f_max / f0 + 0.5), std::ceil(NyquistHz(r) / f0) - 1));
  std::vector<bool> excited(static_cast<std::size_t>(k_max) + 1, false);
  for (double f : excited_hz) {
    const auto k = static_cast<std::size_t>(std::lround(f / f0));
    if (k < excited.size()) excited[k] = true;
  }
  double power_excited = 0.0, power_other = 0.0, variance_excited = 0.0;
  for (int k = 1; k <= k_max; ++k) {
    const double w = 2.0 * std::numbers::pi * k * f0;
    std::vector<Complex> per_period;
    Complex mean = 0.0;
    for (int p = 0; p < win.periods; ++p) {
      per_period.push_back(
          Coefficient(r.t_s, y, win.t_a + p * period, win.t_a + (p + 1) * period, w));
      mean += per_period.back();
    }
    mean /= static_cast<double>(win.periods);
    if (!excited[static_cast<std::size_t>(k)]) {
      power_other += std::norm(mean);
      continue;
    }
    power_excited += std::norm(mean);
    if (win.periods < 2) continue;
    double scatter = 0.0;
    for (const Complex& c : per_period) scatter += std::norm(c - mean);
    variance_excited += scatter / (win.periods * (win.periods - 1.0));
  }
  out.defined = true;
  out.distortion_percent = 100.0 * std::sqrt(power_other / power_excited);
  out.noise_percent =
      win.periods < 2 ? std::nan("") : 100.0 * std::sqrt(variance_excited / power_excited);
  return out;
}

}  // namespace hydroservo
