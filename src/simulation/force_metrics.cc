#include "simulation/force_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

namespace hydroservo {
namespace {

std::optional<DwellMetrics> Dwell(const SignalLog& signals, const DwellWindow& w) {
  const auto t = signals.Column("t_s");
  const auto piston = signals.Column("piston_force_n");
  const auto external = signals.Column("external_force_n");
  std::size_t start = 0;
  while (start < t.size() && !(std::abs(piston[start] - w.force_n) <= w.band_n)) ++start;
  if (start == t.size()) return std::nullopt;
  DwellMetrics d{t[start], 0.0, 0.0, 0.0, 0.0};
  std::size_t n = 0;
  for (std::size_t i = start; i < t.size() && t[i] <= t[start] + w.dwell_s; ++i, ++n) {
    d.mean_external_force_n += external[i];
    d.mean_piston_force_n += piston[i];
    d.max_external_force_error_n =
        std::max(d.max_external_force_error_n, std::abs(external[i] - w.force_n));
    d.covered_s = t[i] - t[start];
  }
  d.mean_external_force_n /= static_cast<double>(n);
  d.mean_piston_force_n /= static_cast<double>(n);
  return d;
}

}  // namespace

const char* ToString(PressOutcome o) {
  switch (o) {
    case PressOutcome::kHeld:
      return "held";
    case PressOutcome::kNotReached:
      return "not_reached";
    case PressOutcome::kNotHeld:
      return "not_held";
  }
  return "not_held";
}

PressVerdict JudgePress(const SignalLog& signals, const DwellWindow& w) {
  const auto t = signals.Column("t_s");
  const auto f = signals.Column("external_force_n");
  const auto error_n = [&](std::size_t i) { return f[i] - w.force_n; };
  const auto in_band = [&](std::size_t i) { return std::abs(error_n(i)) <= w.band_n; };
  // A force that jumps across the whole band between two instants has reached the setpoint too.
  const auto crosses = [&](std::size_t i) {
    return i > 0 && (error_n(i - 1) < 0.0) != (error_n(i) < 0.0);
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  PressVerdict v{PressOutcome::kNotReached, nan, 0.0, nan, 0.0, nan, nan, false, ""};
  for (std::size_t i = 0; i < t.size(); ++i)
    if (i == 0 || f[i] > v.peak_force_n) v.peak_force_n = f[i], v.peak_at_s = t[i];
  v.overshot = v.peak_force_n > w.force_n + w.band_n;
  std::size_t first = 0;
  while (first < t.size() && !in_band(first) && !crosses(first)) ++first;
  if (first == t.size()) {
    for (std::size_t i = 0; i < t.size(); ++i)
      if (i == 0 || std::abs(error_n(i)) < v.worst_error_n) {
        v.worst_error_n = std::abs(error_n(i));
        v.worst_error_at_s = t[i];
      }
    v.reason = fmt::format(
        "the workpiece force never came within {:g} N of {:g} N (closest {:.1f} N off, at {:.3f} "
        "s)",
        w.band_n, w.force_n, v.worst_error_n, v.worst_error_at_s);
    return v;
  }
  const double step_s = t.size() > 1 ? t[1] - t[0] : 0.0;
  const double dwell_s = w.dwell_s * (1.0 - 1e-9);  // spans of the grid's sums, not rounding
  // The worst |error| from instant `from` over the dwell after it (or to the run's end).
  const auto worst_over_dwell = [&](std::size_t from) {
    for (std::size_t i = from; i < t.size() && t[i] <= t[from] + w.dwell_s; ++i)
      if (std::abs(error_n(i)) > v.worst_error_n) {
        v.worst_error_n = std::abs(error_n(i));
        v.worst_error_at_s = t[i];
      }
  };
  // Stretches in the band: held when one spans dwell_s (to within an output step where the
  // band's edges fall between instants); it counts from its own entry.
  for (std::size_t i = first; i < t.size();) {
    if (!in_band(i)) {
      ++i;
      continue;
    }
    std::size_t end = i;
    while (end + 1 < t.size() && in_band(end + 1)) ++end;
    const double length_s = t[end] - t[i];
    if (length_s + step_s >= dwell_s && (end + 1 < t.size() || length_s >= dwell_s)) {
      v.outcome = PressOutcome::kHeld;
      v.from_s = t[i];
      v.longest_in_band_s = length_s;
      worst_over_dwell(i);
      v.reason = fmt::format(
          "the workpiece force stayed within {:g} N of {:g} N for {:g} s from {:.3f} s (at most "
          "{:.1f} N off)",
          w.band_n, w.force_n, w.dwell_s, t[i], v.worst_error_n);
      return v;
    }
    v.longest_in_band_s = std::max(v.longest_in_band_s, length_s);
    i = end + 1;
  }
  v.outcome = PressOutcome::kNotHeld;
  v.from_s = t[first];
  worst_over_dwell(first);
  if (v.worst_error_n <= w.band_n)
    v.reason = fmt::format(
        "the run ended {:.3f} s into the dwell of {:g} s, the workpiece force within {:g} N of "
        "{:g} N until then: lengthen duration_s",
        t.back() - t[first], w.dwell_s, w.band_n, w.force_n);
  else
    v.reason = fmt::format(
        "the workpiece force left the {:g} N band about {:g} N during the dwell: {:.1f} N off at "
        "{:.3f} s (first in the band at {:.3f} s; longest stretch in it {:.3f} s of {:g} s)",
        w.band_n, w.force_n, v.worst_error_n, v.worst_error_at_s, t[first], v.longest_in_band_s,
        w.dwell_s);
  return v;
}

std::optional<DwellWindow> PressDwell(const Scenario& s) {
  const auto* press = std::get_if<PressCycleOptions>(&s.controller);
  if (!press) return std::nullopt;
  return DwellWindow{press->press_force_n, press->dwell_band_n, press->dwell_s};
}

std::optional<ForceMetrics> ComputeForceMetrics(const SignalLog& signals,
                                                const std::optional<DwellWindow>& dwell) {
  if (!signals.Has("cap_pressure_pa") || !signals.Has("rod_pressure_pa") ||
      !signals.Has("piston_force_n") || signals.empty())
    return std::nullopt;
  const auto cap = signals.Column("cap_pressure_pa");
  const auto rod = signals.Column("rod_pressure_pa");
  const auto piston = signals.Column("piston_force_n");
  ForceMetrics m{*std::max_element(cap.begin(), cap.end()),
                 *std::max_element(rod.begin(), rod.end()),
                 std::min(*std::min_element(cap.begin(), cap.end()),
                          *std::min_element(rod.begin(), rod.end())),
                 0.0,
                 std::nullopt,
                 std::nullopt};
  for (double f : piston)
    m.max_abs_piston_force_n = std::max(m.max_abs_piston_force_n, std::abs(f));
  if (dwell && signals.Has("external_force_n")) {
    m.dwell = Dwell(signals, *dwell);
    m.press = JudgePress(signals, *dwell);
  }
  return m;
}

}  // namespace hydroservo
