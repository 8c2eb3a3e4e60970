#include "simulation/result_warnings.h"

#include <fmt/format.h>

#include "model/plant_kinds.h"
#include "simulation/end_stop_contacts.h"
#include "simulation/force_metrics.h"
#include "simulation/supply_extremes.h"

namespace hydroservo {

std::vector<std::string> ResultWarnings(const Scenario& s, const SimulationResult& r) {
  std::vector<std::string> out;
  if (const auto force = ComputeForceMetrics(r.signals, PressDwell(s)); force && force->press) {
    const PressVerdict& v = *force->press;
    // A press that did not hold its force is the run's answer, whatever the other figures say.
    if (v.outcome != PressOutcome::kHeld)
      out.push_back(fmt::format("press cycle {}: {}", ToString(v.outcome), v.reason));
    if (v.overshot)
      out.push_back(fmt::format(
          "press cycle: the workpiece force peaked at {:.1f} N at {:.3f} s and passed its target "
          "(press_force_n less any other external force) by more than dwell_band_n (the part saw "
          "more than the setpoint)",
          v.peak_force_n, v.peak_at_s));
  }
  const std::vector<EndStopContact> contacts =
      EndStopContacts(r.signals, RangesOf(s.plant).half_stroke_m);
  if (!contacts.empty())
    out.push_back(fmt::format(
        "the piston hit its end stops: {} (the result depends on end_stop_stiffness_n_per_m and "
        "end_stop_damping_n_s_per_m2 there)",
        DescribeEndStopContacts(contacts)));
  if (const std::optional<SupplyExtremes> supply = ComputeSupplyExtremes(s, r.signals)) {
    if (const auto& empty = supply->accumulator_empty)
      out.push_back(fmt::format(
          "the accumulator ran empty at {:.3f} s ({:.3f} s in all): its oil volume reached its "
          "lower bound and p_s fell to {:.3f} MPa at {:.3f} s with only the pump to hold it (a "
          "larger accumulator_volume_m3, a lower accumulator_precharge_pa or a larger pump)",
          empty->first_s, empty->total_s, supply->min_pa * 1e-6, supply->min_at_s));
    if (const auto& full = supply->accumulator_full)
      out.push_back(fmt::format(
          "the accumulator was full at {:.3f} s ({:.3f} s in all): its oil volume reached "
          "accumulator_volume_m3 - accumulator_dead_volume_m3, so it stored nothing more and p_s "
          "peaked at {:.3f} MPa (a larger accumulator_volume_m3 or a higher precharge)",
          full->first_s, full->total_s, supply->peak_pa * 1e-6));
  }
  return out;
}

}  // namespace hydroservo
