#pragma once
// What a run's pump supply went through, from its signals: the supply pressure's minimum and peak
// (and when), and whether its accumulator ran empty or full. Read by the run summary and by
// ResultWarnings, so that a press fed by a pump is reported by what the pump gave, not by the
// plant's nominal supply_pressure_pa.

#include <optional>

#include "simulation/scenario.h"
#include "simulation/signal_log.h"

namespace hydroservo {

/// The first instant a signal held a bound and how long it stayed there in all.
struct BoundContact {
  double first_s;
  double total_s;  ///< the output grid's steps at the bound
};

struct SupplyExtremes {
  double min_pa;
  double min_at_s;
  double peak_pa;
  double peak_at_s;
  /// With an accumulator: its oil volume within 0.1 % of V_C of 0 (empty: it gave all it could,
  /// p_s at or below the precharge) or of V_C (full: it took all it could).
  std::optional<BoundContact> accumulator_empty;
  std::optional<BoundContact> accumulator_full;
};

/// nullopt for a constant supply (no supply_pressure_pa signal).
std::optional<SupplyExtremes> ComputeSupplyExtremes(const Scenario& s, const SignalLog& signals);

}  // namespace hydroservo
