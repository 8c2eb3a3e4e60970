#pragma once
// Figures of merit of a run on a plant with chamber pressures (the two-chamber plant): the peak
// chamber pressures and piston force, and for a press cycle the force held on the workpiece over
// the dwell.

#include <optional>

#include "simulation/scenario.h"
#include "simulation/signal_log.h"

namespace hydroservo {

/// The dwell as the metrics see it, from the true signals (the controller starts its own from the
/// transducers' reading, which may differ by a sample): from the first output instant the piston
/// force A1 P1 - A2 P2 lies within band_n of force_n, for dwell_s.
struct DwellWindow {
  double force_n;
  double band_n;
  double dwell_s;
};

struct DwellMetrics {
  double start_s;
  double covered_s;  ///< of the dwell, inside the run (less than dwell_s when the run ends first)
  double mean_external_force_n;       ///< on the workpiece
  double max_external_force_error_n;  ///< max |F_ext - force_n| over the window
  double mean_piston_force_n;
};

struct ForceMetrics {
  double max_cap_pressure_pa;
  double max_rod_pressure_pa;
  double min_chamber_pressure_pa;  ///< the nearer a chamber came to cavitation
  double max_abs_piston_force_n;
  std::optional<DwellMetrics> dwell;  ///< a press cycle that reached its force
};

/// The dwell of a press-cycle controller; nullopt for another.
std::optional<DwellWindow> PressDwell(const Scenario& s);

/// nullopt when the signals have no cap_pressure_pa, rod_pressure_pa and piston_force_n columns.
std::optional<ForceMetrics> ComputeForceMetrics(const SignalLog& signals,
                                                const std::optional<DwellWindow>& dwell);

}  // namespace hydroservo
