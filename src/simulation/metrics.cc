#include "simulation/metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <vector>

#include "model/signal_names.h"

namespace hydroservo {
namespace {

// The position against time, the part of a run the step metrics read.
struct Trace {
  std::span<const double> t, y;
  std::size_t size() const { return t.size(); }
};

// Time at which y crosses `level` between rows i-1 and i, by linear interpolation.
double CrossingTime(const Trace& s, std::size_t i, double level) {
  if (i == 0) return s.t[0];
  const double y0 = s.y[i - 1], y1 = s.y[i];
  if (y1 == y0) return s.t[i];
  return s.t[i - 1] + (level - y0) / (y1 - y0) * (s.t[i] - s.t[i - 1]);
}

// A swing about the mean of rows [begin, end) that does not decay and is wider than floor_m: at
// least two whole periods (three upward crossings of the mean, with a hysteresis of half the
// amplitude so that rounding and ADC dither do not count), and the later half's amplitude at
// least half the earlier half's. Mean, amplitude and frequency are then taken over the whole
// periods between the first and the last upward crossing, so a part period does not bias them.
std::optional<SustainedOscillation> FindOscillation(const Trace& s, std::size_t begin,
                                                    std::size_t end, double floor_m) {
  if (end - begin < 8) return std::nullopt;
  double sum = 0.0;
  for (std::size_t i = begin; i < end; ++i) sum += s.y[i];
  const double rough_mean = sum / static_cast<double>(end - begin);
  const std::size_t middle = begin + (end - begin) / 2;
  double early = 0.0, late = 0.0;
  for (std::size_t i = begin; i < end; ++i) {
    double& a = i < middle ? early : late;
    a = std::max(a, std::abs(s.y[i] - rough_mean));
  }
  const double amplitude = std::max(early, late);
  if (!(amplitude > floor_m) || late < 0.5 * early) return std::nullopt;
  std::vector<std::size_t> upward;  // rows where the swing crosses the mean going up
  int side = 0;
  for (std::size_t i = begin; i < end; ++i) {
    const double d = s.y[i] - rough_mean;
    const int now = d > 0.5 * amplitude ? 1 : d < -0.5 * amplitude ? -1 : 0;
    if (now == 0 || now == side) continue;
    if (side == -1) upward.push_back(i);
    side = now;
  }
  if (upward.size() < 3) return std::nullopt;
  const std::size_t from = upward.front(), to = upward.back();
  double whole_sum = 0.0, high = s.y[from], low = s.y[from];
  for (std::size_t i = from; i < to; ++i) {
    whole_sum += s.y[i];
    high = std::max(high, s.y[i]);
    low = std::min(low, s.y[i]);
  }
  const double periods = static_cast<double>(upward.size() - 1);
  return SustainedOscillation{0.5 * (high - low), periods / (s.t[to] - s.t[from]),
                              whole_sum / static_cast<double>(to - from)};
}

void AddStepMetrics(const Trace& s, const Reference& reference, const StepMetricOptions& o,
                    RunMetrics& m) {
  // The step instant is the first breakpoint; the response is measured from the row there.
  const double t_step = reference.breakpoints_s().front();
  const auto first =
      std::find_if(s.t.begin(), s.t.end(), [&](double t_s) { return t_s >= t_step - 1e-12; });
  if (first == s.t.end()) return;
  const std::size_t i0 = static_cast<std::size_t>(first - s.t.begin());
  const double y0 = s.y[i0];
  // A step of zero height has no rise, overshoot or settling to measure.
  const double step_m = reference.StepTarget() - reference.Value(std::nextafter(t_step, -HUGE_VAL));
  if (step_m == 0.0) return;
  // Swings below a thousandth of the step are rounding, not a limit cycle worth a report.
  m.oscillation =
      FindOscillation(s, s.size() - (s.size() - i0) / 4, s.size(), 1e-3 * std::abs(step_m));
  double yf = s.y.back();
  if (m.oscillation) yf = m.oscillation->mean_m;
  const double change = yf - y0;
  m.steady_state_error_m = reference.StepTarget() - yf;
  if (change == 0.0) return;
  const double dir = change > 0 ? 1.0 : -1.0;
  // Rise: first crossings of the low and high levels.
  std::optional<double> t_low, t_high;
  double peak = y0;
  for (std::size_t i = i0; i < s.size(); ++i) {
    const double progress = (s.y[i] - y0) / change;
    if (!t_low && progress >= o.rise_low) t_low = CrossingTime(s, i, y0 + o.rise_low * change);
    if (!t_high && progress >= o.rise_high) t_high = CrossingTime(s, i, y0 + o.rise_high * change);
    if (dir * s.y[i] > dir * peak) peak = s.y[i];
  }
  if (t_low && t_high) m.rise_time_s = *t_high - *t_low;
  m.overshoot_percent = std::max(0.0, 100.0 * dir * (peak - yf) / std::abs(change));
  // Settling: the last row outside the band, then the time the response enters it for good.
  const double band = o.settling_threshold * std::abs(change);
  if (m.oscillation && m.oscillation->amplitude_m > band) return;  // it never settles
  std::size_t last_out = s.size();
  for (std::size_t i = s.size(); i-- > i0;) {
    if (std::abs(s.y[i] - yf) > band) {
      last_out = i;
      break;
    }
  }
  if (last_out == s.size()) {
    m.settling_time_s = 0.0;
  } else if (last_out + 1 < s.size()) {
    const double edge = s.y[last_out] > yf ? yf + band : yf - band;
    m.settling_time_s = CrossingTime(s, last_out + 1, edge) - t_step;
  }
  // A response that enters its band only in the last tenth of the run, or still drifts there (the
  // means of the last two tenths differ by more than a quarter of the band), has not shown that
  // it stays: its last sample is no final value, and the metrics would measure the run's length.
  const double t_end_s = s.t.back();
  const double tenth_s = 0.1 * (t_end_s - t_step);
  const auto mean_over = [&](double from_s, double to_s) {
    double sum = 0.0;
    int n = 0;
    for (std::size_t i = i0; i < s.size(); ++i)
      if (s.t[i] >= from_s && s.t[i] <= to_s) sum += s.y[i], ++n;
    return n > 0 ? sum / n : s.y.back();
  };
  const double drift_m =
      mean_over(t_end_s - tenth_s, t_end_s) - mean_over(t_end_s - 2 * tenth_s, t_end_s - tenth_s);
  // A limit cycle inside the band has its mean over whole periods already: no drift to test.
  const bool drifting = !m.oscillation && std::abs(drift_m) > 0.25 * band;
  if (!m.settling_time_s || *m.settling_time_s > 0.9 * (t_end_s - t_step) || drifting) {
    m.rise_time_s.reset();
    m.settling_time_s.reset();
    m.overshoot_percent.reset();
    m.steady_state_error_m.reset();
    m.unsettled = true;
  }
}

}  // namespace

std::optional<SustainedOscillation> FinalOscillation(const SignalLog& log, double after_s,
                                                     double floor_m) {
  const Trace s{log.Column(signal_name::kTimeS), log.Column(signal_name::kPositionM)};
  const auto first = std::lower_bound(s.t.begin(), s.t.end(), after_s);
  const std::size_t begin = static_cast<std::size_t>(first - s.t.begin());
  return FindOscillation(s, s.size() - (s.size() - begin) / 2, s.size(), floor_m);
}

std::string StepVerdict(const RunMetrics& m, bool step) {
  if (!step || m.coarse_grid) return "";
  if (m.settling_time_s) return "settled";
  if (m.oscillation) return "oscillating";
  return m.unsettled ? "unsettled" : "";  // "": a step of no height, nothing to settle
}

RunMetrics ComputeMetrics(const SignalLog& log, const Reference& reference, bool closed_loop,
                          const StepMetricOptions& options) {
  RunMetrics m;
  const Trace s{log.Column(signal_name::kTimeS), log.Column(signal_name::kPositionM)};
  const auto velocity = log.Column(signal_name::kVelocityMS);
  const auto r = log.Column(signal_name::kReferenceM);
  // A plant without a load pressure (none yet) has no peak of it.
  const bool has_pressure = log.Has(signal_name::kLoadPressurePa);
  double sum_sq = 0.0, worst = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    m.peak_speed_m_s = std::max(m.peak_speed_m_s, std::abs(velocity[i]));
    const double e = r[i] - s.y[i];
    sum_sq += e * e;
    worst = std::max(worst, std::abs(e));
  }
  if (has_pressure)
    for (double p : log.Column(signal_name::kLoadPressurePa))
      m.max_abs_load_pressure_pa = std::max(m.max_abs_load_pressure_pa, std::abs(p));
  m.final_position_m = s.y.back();
  // Peaks and crossings read off a grid coarser than the motion are the grid's, not the run's.
  if (s.size() >= 2 && s.t[1] - s.t[0] > kCoarsestMetricsGridS * (1.0 + 1e-9)) {
    m.coarse_grid = true;
    m.peak_speed_m_s = m.max_abs_load_pressure_pa = std::numeric_limits<double>::quiet_NaN();
    return m;
  }
  if (!closed_loop) return m;
  m.rms_tracking_error_m = std::sqrt(sum_sq / static_cast<double>(s.size()));
  m.max_tracking_error_m = worst;
  if (reference.is_step()) AddStepMetrics(s, reference, options, m);
  return m;
}

}  // namespace hydroservo
