#include "identification/identify.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "identification/delay.h"
#include "identification/model_checks.h"
#include "identification/srivc.h"

namespace hydroservo {
namespace {

RecordReport Report(const TransferFunction& model, const IoRecord& r, const Removed& removed,
                    const Linearity& linearity) {
  RecordReport report{removed, SimulateFromEstimatedStart(model, r), linearity, 0.0};
  report.fit_percent = FitPercent(r.y, report.start.y);
  for (std::size_t i = 0; i < r.y.size(); ++i)
    report.sum_squared_error += (r.y[i] - report.start.y[i]) * (r.y[i] - report.start.y[i]);
  report.samples = r.y.size();
  report.start.y.clear();
  return report;
}

// `g` (of a lower structure) with the poles and zeros `m` has more, placed a decade above the
// highest measured line where they leave the measured band alone: poles p_i / (s + p_i) (unit
// gain), zeros (s / z_j + 1), each at its own place so that no pair cancels exactly.
TransferFunction Padded(const TransferFunction& g, const ModelStructure& low,
                        const ModelStructure& m, double w_max_rad_s) {
  Polynomial num = g.Normalized().num(), den = g.Normalized().den();
  for (int i = 0; i < m.den_order - low.den_order; ++i) {
    const double p = 10.0 * w_max_rad_s * (1.0 + 0.5 * i);
    num = num * p;
    den = den * Polynomial({1.0, p});
  }
  for (int j = 0; j < m.num_order - low.num_order; ++j) {
    const double z = 10.0 * w_max_rad_s * (1.25 + 0.5 * j);
    num = num * Polynomial({1.0 / z, 1.0});
  }
  return TransferFunction(num, den);
}

// Among the lower structures whose frequency-domain fit is stable, padded to `m`, the start
// that simulates the records best (one simulation each: cheap next to an output-error fit).
std::optional<TransferFunction> BestLowerStart(const std::vector<IoRecord>& records,
                                               const std::vector<FrfPoint>& frf,
                                               const ModelStructure& m) {
  std::optional<TransferFunction> best;
  double best_cost = 0.0;
  for (int n = m.den_order - 1; n >= (m.integrator ? 2 : 1); --n)
    for (int z = std::min(m.num_order, n - 1); z >= 0; --z) {
      const ModelStructure low{n, z, m.integrator};
      if (2 * frf.size() < static_cast<std::size_t>(low.parameters())) continue;
      const TransferFunction g = FitFrequencyResponse(frf, low);
      if (ReflectUnstablePoles(g, low).second != 0) continue;
      const TransferFunction start = Padded(g, low, m, frf.back().frequency_rad_s);
      const double cost = SimulationCost(records, start);
      if (std::isfinite(cost) && (!best || cost < best_cost)) best = start, best_cost = cost;
    }
  return best;
}

}  // namespace

void IdentifyOptions::Validate() const {
  structure.Validate();
  if (skip_s && !(*skip_s >= 0.0))
    throw std::invalid_argument(fmt::format(
        "--skip-s {:g}: must be >= 0 s (leave it out for a fifth of each record)", *skip_s));
  if (!(delay_s >= 0.0 && std::isfinite(delay_s)))
    throw std::invalid_argument(
        fmt::format("--delay-s {:g}: must be a time >= 0 s, or auto", delay_s));
  if (!(max_delay_s >= 0.0 && std::isfinite(max_delay_s)))
    throw std::invalid_argument(fmt::format("--max-delay-s {:g}: must be >= 0 s", max_delay_s));
  if (fit_samples_at_most < 100)
    throw std::invalid_argument(fmt::format(
        "fit_samples_at_most {}: the fits need at least 100 samples", fit_samples_at_most));
  if (evaluations_per_parameter < 1)
    throw std::invalid_argument(
        fmt::format("evaluations_per_parameter {}: the output-error fit needs at least 1",
                    evaluations_per_parameter));
}

double IdentifyResult::mean_fit_percent() const {
  double sum = 0.0;
  for (const RecordReport& r : records) sum += r.fit_percent;
  return sum / static_cast<double>(records.size());
}

double IdentifyResult::aic(const ModelStructure& m) const {
  double sse = 0.0;
  std::size_t n = 0;
  for (const RecordReport& r : records) sse += r.sum_squared_error, n += r.samples;
  const double samples = static_cast<double>(n);
  // A noise-free record can be fitted to rounding: its V is floored rather than ln 0.
  return samples * std::log(std::max(sse / samples, 1e-300)) + 2.0 * m.parameters();
}

double SkipFor(const IoRecord& r, std::optional<double> skip_s) {
  if (skip_s) return r.t_s.front() + *skip_s;
  return r.t_s.front() + std::min(2.0, 0.2 * (r.t_s.back() - r.t_s.front()));
}

IdentifyMethod ParseIdentifyMethod(const std::string& name) {
  if (name == "auto") return IdentifyMethod::kAuto;
  if (name == "frequency") return IdentifyMethod::kFrequency;
  if (name == "time") return IdentifyMethod::kTime;
  throw std::invalid_argument(
      fmt::format("--method {}: unknown; allowed: auto, frequency, time", name));
}

namespace {

Linearity NotPeriodic() {
  Linearity l;
  l.why_undefined = "no periodic excitation to measure it on (fitted in the time domain)";
  return l;
}

// More spectral lines than a periodic excitation has (a multisine's tones are given one by one:
// the paper's 1-6 Hz in 0.5 Hz steps are 11): a broadband record (a chirp, 245 lines over 200 s; a
// random log), whose peaks grow with its length. In auto such a record is not periodic without
// refining its lines (ExcitedFrequencies), which would correlate the whole record some 40 times
// per line: 1e6 rows of a random log took minutes.
constexpr std::size_t kMostPeriodicLines = 64;

Linearity Broadband() {
  Linearity l;
  l.why_undefined = "the input is not periodic over the record (a step, a log or a chirp)";
  return l;
}

// The frequency path's start: each record's lines, Levy + SK, a second start when that is
// unstable. @throws std::invalid_argument when a record is not periodic or too few lines.
void StartFromFrequencyResponse(const std::vector<IoRecord>& detrended, const IdentifyOptions& o,
                                IdentifyResult& result, std::vector<Linearity>& linearity) {
  std::vector<std::vector<double>> lines;
  std::vector<Linearity> analyzed;
  bool periodic = true;
  const std::size_t refine_at_most =
      o.method == IdentifyMethod::kAuto ? kMostPeriodicLines : SIZE_MAX;
  for (const IoRecord& r : detrended) {
    const double skip = SkipFor(r, o.skip_s);
    lines.push_back(ExcitedFrequencies(r, skip, 0.1, refine_at_most));
    analyzed.push_back(lines.back().size() > refine_at_most
                           ? Broadband()
                           : AnalyzeLinearity(r, lines.back(), skip));
    periodic = periodic && analyzed.back().defined;
  }
  // In auto, a record that is not periodic takes the time-domain start whatever the lines give:
  // their estimates (a chirp has hundreds of lines, each correlated over the whole record) are
  // only checked, so that a refusal names the same reason.
  const bool estimate = periodic || o.method != IdentifyMethod::kAuto;
  std::size_t points = 0;
  for (std::size_t i = 0; i < detrended.size(); ++i) {
    const IoRecord& r = detrended[i];
    const double skip = SkipFor(r, o.skip_s);
    const double nyquist_hz = NyquistHz(r);
    linearity.push_back(analyzed[i]);
    for (double f : lines[i]) {
      ++points;
      if (!estimate) {
        CheckEstimable(r, f, skip, nyquist_hz);
        continue;
      }
      FrfPoint p = EstimateAt(r, f, skip);
      if (analyzed[i].defined) p.distortion_percent = analyzed[i].distortion_percent;
      result.frf.push_back(p);
    }
  }
  if (!estimate) {
    CheckFrequencyPointCount(points, o.structure);
    return;
  }
  std::sort(result.frf.begin(), result.frf.end(), [](const FrfPoint& a, const FrfPoint& b) {
    return a.frequency_rad_s < b.frequency_rad_s;
  });
  std::tie(result.output_error_start, result.reflected_start_poles) =
      ReflectUnstablePoles(FitFrequencyResponse(result.frf, o.structure), o.structure);
}

// The output-error fit from the start the frequency path left in `result` or, on the time-domain
// path, from SRIVC's, its warnings and the records' reports, into `result`.
void FitRecords(const std::vector<IoRecord>& records, const IdentifyOptions& o,
                const std::vector<Removed>& removed, const std::vector<Linearity>& linearity,
                IdentifyResult& result) {
  if (result.time_domain) {
    result.output_error_start = FitTimeDomain(records, o.structure, o.poll);
    result.frf.clear();
    result.reflected_start_poles = 0;
  }
  OutputErrorResult oe = FitOutputError(records, result.output_error_start, o.structure,
                                        o.evaluations_per_parameter, o.poll);
  if (!result.time_domain) {
    // Unstable poles in the frequency-domain fit are the mark of more parameters than the lines
    // pin down, and the reflected start is often far from the optimum. A second start: the best
    // lower structure whose frequency-domain fit is stable, padded with fast poles and zeros;
    // the output-error fit with the lower cost is kept.
    if (result.reflected_start_poles > 0) {
      if (const auto start = BestLowerStart(records, result.frf, o.structure)) {
        const OutputErrorResult second =
            FitOutputError(records, *start, o.structure, o.evaluations_per_parameter, o.poll);
        if (second.cost < oe.cost) oe = second;
      }
    }
  }
  result.model = oe.model;
  result.output_error_iterations = oe.iterations;
  result.output_error_status = oe.status;
  if (!Converged(oe.status))
    result.warnings.push_back(fmt::format(
        "the output-error fit {} ({} iteration(s)): the model is its last iterate, not a "
        "converged minimum",
        Describe(oe.status), oe.iterations));
  if (result.time_domain)
    if (auto w = StartDisagreement(records, result.output_error_start, result.model))
      result.warnings.push_back(*w);
  if (!result.frf.empty())  // the lines, sorted by frequency
    for (std::string& w : PolesBeyondExcitation(result.model, result.frf.back().frequency_rad_s))
      result.warnings.push_back(std::move(w));
  std::vector<std::string> names;
  for (const IoRecord& r : records) names.push_back(r.name);
  for (std::string& w : NonlinearRecords(linearity, names)) result.warnings.push_back(std::move(w));
  for (std::size_t i = 0; i < records.size(); ++i)
    result.records.push_back(Report(result.model, records[i], removed[i], linearity[i]));
}

std::size_t Samples(const std::vector<IoRecord>& records) {
  std::size_t n = 0;
  for (const IoRecord& r : records) n += r.t_s.size();
  return n;
}

double FastestRootRadS(const TransferFunction& g) {
  double fastest = 0.0;
  for (const Complex& p : g.Poles()) fastest = std::max(fastest, std::abs(p));
  for (const Complex& z : g.Zeros()) fastest = std::max(fastest, std::abs(z));
  return fastest;
}

}  // namespace

IdentifyResult Identify(const std::vector<IoRecord>& records, const IdentifyOptions& o) {
  o.Validate();
  IdentifyResult result;
  std::vector<IoRecord> detrended = records;
  std::vector<Removed> removed;
  std::vector<Linearity> linearity;
  for (IoRecord& r : detrended) removed.push_back(Detrend(r, o.detrend));
  const double dt_s =
      detrended.front().t_s.size() > 1 ? detrended.front().t_s[1] - detrended.front().t_s[0] : 0.0;
  if (o.estimate_delay) {
    result.delay_samples = EstimateDelaySamples(
        detrended, o.structure, static_cast<int>(std::floor(o.max_delay_s / dt_s + 1e-9)));
  } else if (o.delay_s > 0.0) {
    result.delay_samples = static_cast<int>(std::lround(o.delay_s / dt_s));
  }
  for (const IoRecord& r : detrended)
    if (result.delay_samples > 0 &&
        static_cast<std::size_t>(result.delay_samples) * 2 > r.t_s.size())
      throw std::invalid_argument(
          fmt::format("{}: a delay of {:g} s leaves less than half of the record's {:g} s to fit",
                      r.name, result.delay_samples * dt_s, r.t_s.back() - r.t_s.front()));
  result.delay_s = result.delay_samples * dt_s;
  for (IoRecord& r : detrended) r = DelayInput(std::move(r), result.delay_samples);
  if (o.method != IdentifyMethod::kTime) {
    try {
      StartFromFrequencyResponse(detrended, o, result, linearity);
    } catch (const TooFewFrequencies& e) {
      // Periodic records excite their lines alone, in the time domain too: a sine fits any model
      // with its gain and phase there, a 99 % fit of nothing.
      const bool periodic = std::all_of(linearity.begin(), linearity.end(),
                                        [](const Linearity& l) { return l.defined; });
      if (o.method == IdentifyMethod::kFrequency || periodic)
        throw TooFewFrequencies(fmt::format(
            "{}; the records are periodic, so a time-domain fit has no more to go on", e.what()));
      result.time_domain_reason = e.what();
    } catch (const std::invalid_argument& e) {
      if (o.method == IdentifyMethod::kFrequency) throw;
      result.time_domain_reason = e.what();
    }
  }
  // An input that is not periodic (a step, a log, a chirp) has no exact frequency response at
  // its lines: in auto, the time-domain start alone (one output-error fit, not two).
  if (o.method == IdentifyMethod::kAuto && result.time_domain_reason.empty())
    for (std::size_t i = 0; i < detrended.size(); ++i)
      if (!linearity[i].defined && result.time_domain_reason.empty())
        result.time_domain_reason =
            fmt::format("{}: {}", detrended[i].name, linearity[i].why_undefined);
  result.time_domain = o.method == IdentifyMethod::kTime || !result.time_domain_reason.empty();
  if (result.time_domain && linearity.size() != detrended.size())
    linearity.assign(detrended.size(), NotPeriodic());
  const std::size_t factor = FitDecimation(detrended, o.fit_samples_at_most);
  if (factor > 1) {
    std::vector<IoRecord> decimated;
    for (const IoRecord& r : detrended) decimated.push_back(DecimateRecord(r, factor));
    const double top_rad_s = DecimatedBandTopRadS(decimated.front());
    const double rate_hz = 1.0 / (decimated.front().t_s[1] - decimated.front().t_s[0]);
    IdentifyResult fast = result;
    try {
      FitRecords(decimated, o, removed, linearity, fast);
      const double fastest_rad_s = FastestRootRadS(fast.model);
      if (fastest_rad_s <= top_rad_s) {
        fast.decimation = factor;
        fast.decimation_note = fmt::format(
            "fitted on one sample in {} ({:g} Hz, {} of {} samples; the input averaged over each "
            "new sample, the output over a centred window: a boxcar pre-filter against aliasing): "
            "the model's "
            "fastest pole or zero, {:.4g} rad/s, lies below a tenth of that rate ({:.4g} rad/s); "
            "the fit % is on those samples",
            factor, rate_hz, Samples(decimated), Samples(detrended), fastest_rad_s, top_rad_s);
        return fast;
      }
      result.decimation_note = fmt::format(
          "fitted on all {} samples: on one sample in {} ({:g} Hz) the model's fastest pole or "
          "zero, {:.4g} rad/s, lay above a tenth of that rate ({:.4g} rad/s)",
          Samples(detrended), factor, rate_hz, fastest_rad_s, top_rad_s);
    } catch (const std::invalid_argument& e) {
      // What the decimated records refuse (too little excitation left for SRIVC) every sample
      // may still give.
      result.decimation_note =
          fmt::format("fitted on all {} samples: on one sample in {} ({:g} Hz): {}",
                      Samples(detrended), factor, rate_hz, e.what());
    }
  }
  FitRecords(detrended, o, removed, linearity, result);
  return result;
}

std::optional<std::string> StartDisagreement(const std::vector<IoRecord>& records,
                                             const TransferFunction& start,
                                             const TransferFunction& fit) {
  // SRIVC's instruments make its estimate consistent under noise, and the output-error fit then
  // only polishes it: a fit whose response to a record moved further from the start's was not
  // refined from the optimum's neighbourhood (too little excitation for the structure, or what
  // the start does not model), and its minimum may be any.
  constexpr double kDisagreementPercent = 10.0;
  for (const IoRecord& r : records) {
    const std::vector<double> y_fit = SimulateFromEstimatedStart(fit, r).y;
    const std::vector<double> y_start = SimulateFromEstimatedStart(start, r).y;
    const double differ_percent = 100.0 - FitPercent(y_fit, y_start);
    if (!(differ_percent <= kDisagreementPercent))
      return fmt::format(
          "{}: the time-domain start (SRIVC) and the output-error fit disagree (their responses "
          "differ by {:.3g} % of the fit's spread): the record does not pin the model down, so it "
          "may be a wrong one however well it fits; check it on another record (--validate), "
          "with fewer parameters, or with --method frequency on a periodic record",
          r.name, differ_percent);
  }
  return std::nullopt;
}

RecordReport ValidateOn(const TransferFunction& model, IoRecord r, const IdentifyOptions& o) {
  const Removed removed = Detrend(r, o.detrend);
  if (o.delay_s > 0.0 && r.t_s.size() > 1)
    r = DelayInput(std::move(r), static_cast<int>(std::lround(o.delay_s / (r.t_s[1] - r.t_s[0]))));
  const double skip = SkipFor(r, o.skip_s);
  Linearity linearity = NotPeriodic();
  try {
    const std::vector<double> lines = ExcitedFrequencies(r, skip, 0.1, kMostPeriodicLines);
    linearity = lines.size() > kMostPeriodicLines ? Broadband() : AnalyzeLinearity(r, lines, skip);
  } catch (const std::invalid_argument&) {
    // A validation record need not be periodic: its fit is measured all the same.
  }
  return Report(model, r, removed, linearity);
}

}  // namespace hydroservo
