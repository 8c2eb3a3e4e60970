#include "simulation/force_metrics.h"

#include <algorithm>
#include <cmath>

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
                 0.0, std::nullopt};
  for (double f : piston)
    m.max_abs_piston_force_n = std::max(m.max_abs_piston_force_n, std::abs(f));
  if (dwell && signals.Has("external_force_n")) m.dwell = Dwell(signals, *dwell);
  return m;
}

}  // namespace hydroservo
