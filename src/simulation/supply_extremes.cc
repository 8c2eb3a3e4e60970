#include "simulation/supply_extremes.h"

#include <cstddef>

#include "model/signal_names.h"
#include "model/supplied_plant.h"

namespace hydroservo {
namespace {

// The share of the usable volume V_C within which the oil volume counts as at its bound: the
// smooth clamp reaches the bound exactly, the solver within its tolerance.
constexpr double kBoundShare = 1e-3;

// Where `hits` holds on the output grid t: the first instant and the steps' total.
template <class Hit>
std::optional<BoundContact> ContactOf(std::span<const double> t, std::span<const double> v,
                                      Hit hits) {
  std::optional<BoundContact> c;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!hits(v[i])) continue;
    if (!c) c = BoundContact{t[i], 0.0};
    if (i + 1 < v.size()) c->total_s += t[i + 1] - t[i];
  }
  return c;
}

}  // namespace

std::optional<SupplyExtremes> ComputeSupplyExtremes(const Scenario& s, const SignalLog& signals) {
  if (s.supply.kind == SupplyKind::kConstant || !signals.Has(signal_name::kSupplyPressurePa) ||
      signals.size() == 0)
    return std::nullopt;
  const auto t = signals.Column("t_s");
  const auto p = signals.Column(signal_name::kSupplyPressurePa);
  SupplyExtremes e{p[0], t[0], p[0], t[0], std::nullopt, std::nullopt};
  for (std::size_t i = 1; i < p.size(); ++i) {
    if (p[i] < e.min_pa) e.min_pa = p[i], e.min_at_s = t[i];
    if (p[i] > e.peak_pa) e.peak_pa = p[i], e.peak_at_s = t[i];
  }
  if (!signals.Has(signal_name::kAccumulatorOilVolumeM3)) return e;
  const PumpSupplyParameters r = Resolved(s.supply.pump, SupplyContextOf(s.plant));
  const double usable_m3 = r.accumulator_volume_m3 - r.accumulator_dead_volume_m3;
  const auto oil = signals.Column(signal_name::kAccumulatorOilVolumeM3);
  e.accumulator_empty = ContactOf(t, oil, [&](double v) { return v <= kBoundShare * usable_m3; });
  e.accumulator_full =
      ContactOf(t, oil, [&](double v) { return v >= (1.0 - kBoundShare) * usable_m3; });
  return e;
}

}  // namespace hydroservo
