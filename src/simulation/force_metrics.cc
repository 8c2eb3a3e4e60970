#include "simulation/force_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "model/signal_names.h"

namespace hydroservo {
namespace {

// How late the workpiece force may enter the band after the piston force the press cycle times
// its dwell by, as a share of the dwell, and still have been held for the dwell the cycle ran.
constexpr double kCycleLagShare = 0.1;

// The force on the part at each row, and the force the part sees when the piston holds the press
// cycle's setpoint: press_force_n itself when the external force is the part's alone; else the
// setpoint less the other terms (a tool's weight, a process force) on the same position and
// velocity, as the piston holds press_force_n against their sum. The part's own force against
// press_force_n could never be "held" beside a constant force larger than the band.
struct PartForces {
  std::vector<double> force_n, target_n;
};
PartForces PartForceN(const SignalLog& signals, const DwellWindow& w) {
  const auto external = signals.Column(signal_name::kExternalForceN);
  PartForces p{{external.begin(), external.end()}, std::vector<double>(external.size(), w.force_n)};
  if (w.workpieces.empty()) return p;
  const auto t = signals.Column(signal_name::kTimeS);
  const auto x = signals.Column(signal_name::kPositionM);
  const auto v = signals.Column(signal_name::kVelocityMS);
  for (std::size_t i = 0; i < t.size(); ++i) {
    p.force_n[i] = 0.0;
    for (const ExternalForce& f : w.workpieces) p.force_n[i] += f.Force(t[i], x[i], v[i]);
    p.target_n[i] = w.force_n - (external[i] - p.force_n[i]);
  }
  return p;
}

std::optional<DwellMetrics> Dwell(const SignalLog& signals, const DwellWindow& w) {
  const auto t = signals.Column(signal_name::kTimeS);
  const auto piston = signals.Column(signal_name::kPistonForceN);
  const PartForces part = PartForceN(signals, w);
  std::size_t start = 0;
  while (start < t.size() && !(std::abs(piston[start] - w.force_n) <= w.band_n)) ++start;
  if (start == t.size()) return std::nullopt;
  DwellMetrics d{t[start], 0.0, 0.0, 0.0, 0.0};
  std::size_t n = 0;
  for (std::size_t i = start; i < t.size() && t[i] <= t[start] + w.dwell_s; ++i, ++n) {
    d.mean_external_force_n += part.force_n[i];
    d.mean_piston_force_n += piston[i];
    d.max_external_force_error_n =
        std::max(d.max_external_force_error_n, std::abs(part.force_n[i] - part.target_n[i]));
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
  const auto t = signals.Column(signal_name::kTimeS);
  const PartForces part = PartForceN(signals, w);
  const std::vector<double>& f = part.force_n;
  const auto error_n = [&](std::size_t i) { return f[i] - part.target_n[i]; };
  const auto in_band = [&](std::size_t i) { return std::abs(error_n(i)) <= w.band_n; };
  // A force that jumps across the whole band between two instants has reached the setpoint too.
  const auto crosses = [&](std::size_t i) {
    return i > 0 && (error_n(i - 1) < 0.0) != (error_n(i) < 0.0);
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  PressVerdict v{PressOutcome::kNotReached, nan, 0.0, nan, 0.0, nan, nan, false, ""};
  for (std::size_t i = 0; i < t.size(); ++i)
    if (i == 0 || f[i] > v.peak_force_n) v.peak_force_n = f[i], v.peak_at_s = t[i];
  for (std::size_t i = 0; i < t.size(); ++i) v.overshot = v.overshot || error_n(i) > w.band_n;
  // The setpoint as the messages name it, at instant i.
  const auto target_text = [&](std::size_t i) {
    if (w.workpieces.empty()) return fmt::format("{:g} N", w.force_n);
    return fmt::format("{:.1f} N (press_force_n {:g} N less the other external forces)",
                       part.target_n[i], w.force_n);
  };
  const auto index_at = [&](double time_s) {
    return static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), time_s) - t.begin());
  };
  std::size_t first = 0;
  while (first < t.size() && !in_band(first) && !crosses(first)) ++first;
  if (first == t.size()) {
    for (std::size_t i = 0; i < t.size(); ++i)
      if (i == 0 || std::abs(error_n(i)) < v.worst_error_n) {
        v.worst_error_n = std::abs(error_n(i));
        v.worst_error_at_s = t[i];
      }
    v.reason = fmt::format(
        "the workpiece force never came within {:g} N of {} (closest {:.1f} N off, at {:.3f} s)",
        w.band_n, target_text(index_at(v.worst_error_at_s)), v.worst_error_n, v.worst_error_at_s);
    return v;
  }
  const double step_s = t.size() > 1 ? t[1] - t[0] : 0.0;
  const double dwell_s = w.dwell_s * (1.0 - 1e-9);  // spans of the grid's sums, not rounding
  // The worst |error| from instant `from` to until_s (or to the run's end).
  const auto worst_until = [&](std::size_t from, double until_s) {
    for (std::size_t i = from; i < t.size() && t[i] <= until_s; ++i)
      if (std::abs(error_n(i)) > v.worst_error_n) {
        v.worst_error_n = std::abs(error_n(i));
        v.worst_error_at_s = t[i];
      }
  };
  // The press cycle times its dwell from its piston force (from the chamber pressures), which
  // reaches the band before the workpiece force when friction and inertia lie between them, and
  // returns at that dwell's end: a workpiece force in the band from its entry to there, up to a
  // tenth of the dwell late, was held for the dwell the cycle ran (a press with 400 N of seal
  // friction read not_held, 0.492 s in the band of 0.5 s, 21 ms late).
  const std::optional<DwellMetrics> cycle =
      signals.Has(signal_name::kPistonForceN) ? Dwell(signals, w) : std::nullopt;
  const double cycle_end_s = cycle ? cycle->start_s + w.dwell_s : nan;
  // Stretches in the band: held when one spans dwell_s (to within an output step where the
  // band's edges fall between instants), counted from its own entry, or reaches the cycle's end.
  for (std::size_t i = first; i < t.size();) {
    if (!in_band(i)) {
      ++i;
      continue;
    }
    std::size_t end = i;
    while (end + 1 < t.size() && in_band(end + 1)) ++end;
    const double length_s = t[end] - t[i];
    const double late_s = t[i] - (cycle ? cycle->start_s : t[i]);
    const bool to_cycle_end = late_s > 0.0 && late_s <= kCycleLagShare * w.dwell_s &&
                              t[end] + step_s >= cycle_end_s && end + 1 < t.size();
    if (length_s + step_s >= dwell_s && (end + 1 < t.size() || length_s >= dwell_s)) {
      v.outcome = PressOutcome::kHeld;
      v.from_s = t[i];
      v.longest_in_band_s = length_s;
      // Over the stretch that held: one output step short of dwell_s counts, and the row after
      // it lies outside the band.
      worst_until(i, std::min(t[i] + w.dwell_s, t[end]));
      v.reason = fmt::format(
          "the workpiece force stayed within {:g} N of {} for {:g} s from {:.3f} s (at most "
          "{:.1f} N off)",
          w.band_n, target_text(i), w.dwell_s, t[i], v.worst_error_n);
      return v;
    }
    if (to_cycle_end) {
      v.outcome = PressOutcome::kHeld;
      v.from_s = t[i];
      v.longest_in_band_s = length_s;
      worst_until(i, cycle_end_s);
      v.reason = fmt::format(
          "the workpiece force stayed within {:g} N of {} from {:.3f} s to the end of the "
          "cycle's {:g} s dwell at {:.3f} s (at most {:.1f} N off); the cycle counts its dwell "
          "from its piston force, in the band {:.3f} s earlier (friction and inertia between the "
          "two)",
          w.band_n, target_text(i), t[i], w.dwell_s, cycle_end_s, v.worst_error_n, late_s);
      return v;
    }
    v.longest_in_band_s = std::max(v.longest_in_band_s, length_s);
    i = end + 1;
  }
  v.outcome = PressOutcome::kNotHeld;
  v.from_s = t[first];
  worst_until(first, t[first] + w.dwell_s);
  if (v.worst_error_n <= w.band_n)
    v.reason = fmt::format(
        "the run ended {:.3f} s into the dwell of {:g} s, the workpiece force within {:g} N of "
        "{} until then: lengthen duration_s",
        t.back() - t[first], w.dwell_s, w.band_n, target_text(first));
  else
    v.reason = fmt::format(
        "the workpiece force left the {:g} N band about {} during the dwell: {:.1f} N off at "
        "{:.3f} s (first in the band at {:.3f} s; longest stretch in it {:.3f} s of {:g} s)",
        w.band_n, target_text(index_at(v.worst_error_at_s)), v.worst_error_n, v.worst_error_at_s,
        t[first], v.longest_in_band_s, w.dwell_s);
  return v;
}

std::optional<DwellWindow> PressDwell(const Scenario& s) {
  const auto* press = std::get_if<PressCycleOptions>(&s.controller);
  if (!press) return std::nullopt;
  DwellWindow w{press->press_force_n, press->dwell_band_n, press->dwell_s};
  if (const auto* plant = std::get_if<TwoChamberOptions>(&s.plant);
      plant && plant->external_force.terms.size() > 1)
    for (const ExternalForce& f : plant->external_force.terms)
      if (f.kind == ExternalForceKind::kWorkpiece) w.workpieces.push_back(f);
  return w;
}

std::optional<ForceMetrics> ComputeForceMetrics(const SignalLog& signals,
                                                const std::optional<DwellWindow>& dwell) {
  if (!signals.Has(signal_name::kCapPressurePa) || !signals.Has(signal_name::kRodPressurePa) ||
      !signals.Has(signal_name::kPistonForceN) || signals.empty())
    return std::nullopt;
  const auto cap = signals.Column(signal_name::kCapPressurePa);
  const auto rod = signals.Column(signal_name::kRodPressurePa);
  const auto piston = signals.Column(signal_name::kPistonForceN);
  ForceMetrics m{*std::max_element(cap.begin(), cap.end()),
                 *std::max_element(rod.begin(), rod.end()),
                 std::min(*std::min_element(cap.begin(), cap.end()),
                          *std::min_element(rod.begin(), rod.end())),
                 0.0,
                 std::nullopt,
                 std::nullopt};
  for (double f : piston)
    m.max_abs_piston_force_n = std::max(m.max_abs_piston_force_n, std::abs(f));
  if (dwell && signals.Has(signal_name::kExternalForceN)) {
    m.dwell = Dwell(signals, *dwell);
    m.press = JudgePress(signals, *dwell);
  }
  return m;
}

}  // namespace hydroservo
