#pragma once
// Figures of merit of a run on a plant with chamber pressures (the two-chamber plant): the peak
// chamber pressures and piston force, and for a press cycle the force held on the workpiece over
// the dwell.

#include <optional>
#include <string>
#include <vector>

#include "model/external_force.h"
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
  /// The workpiece terms when the plant's external force sums them with others (a tool's
  /// weight): the part's force is theirs alone, evaluated on the position and velocity, not the
  /// external_force_n column's sum. Empty: that column is the part's force.
  std::vector<ExternalForce> workpieces = {};
};

struct DwellMetrics {
  double start_s;
  double covered_s;  ///< of the dwell, inside the run (less than dwell_s when the run ends first)
  double mean_external_force_n;       ///< on the workpiece
  double max_external_force_error_n;  ///< max |F_part - its target| over the window
  double mean_piston_force_n;
};

/// A press cycle judged on the force on the workpiece (external_force_n), what the press is for.
/// The piston force can sit in the band while the workpiece sees none of it (the piston on its end
/// stop), and the controller's dwell clock runs from the first pass through the band on the way
/// up, so neither tells whether the force was held.
enum class PressOutcome {
  kHeld,        ///< within band_n of force_n for dwell_s without a break: the first such stretch
  kNotReached,  ///< never within the band, nor across it between two output instants
  kNotHeld,     ///< reached, but not in the band for dwell_s without a break
};

/// "held", "not_reached" or "not_held": metrics.json's press.verdict and sweep.csv's column.
const char* ToString(PressOutcome o);

struct PressVerdict {
  PressOutcome outcome;
  /// held: the entry into the band the dwell counts from; otherwise the first entry (NaN for
  /// not_reached).
  double from_s;
  /// The largest |F_part - its target| (force_n less the other terms) over dwell_s from from_s (or
  /// to the run's end), and when; not_reached: the closest the force came.
  double worst_error_n;
  double worst_error_at_s;
  /// The longest stretch in the band (of dwell_s asked); held: the stretch that held.
  double longest_in_band_s;
  /// The largest workpiece force of the run, and when: an overshoot past the band before the dwell
  /// (a part crushed at 2.5 times the setpoint) leaves the verdict held.
  double peak_force_n;
  double peak_at_s;
  bool overshot;       ///< the part's force passed the band's top, its target + band_n
  std::string reason;  ///< one sentence with the numbers, for the summary and the warning
};

struct ForceMetrics {
  double max_cap_pressure_pa;
  double max_rod_pressure_pa;
  double min_chamber_pressure_pa;  ///< the nearer a chamber came to cavitation
  double max_abs_piston_force_n;
  std::optional<DwellMetrics> dwell;  ///< a press cycle that reached its force
  std::optional<PressVerdict> press;  ///< every press cycle
};

/// The verdict of a press cycle on a record with t_s and external_force_n. A stretch in the band
/// counts as dwell_s when it spans it to within one output step (the band is seen at the output
/// instants only).
PressVerdict JudgePress(const SignalLog& signals, const DwellWindow& w);

/// The dwell of a press-cycle controller; nullopt for another.
std::optional<DwellWindow> PressDwell(const Scenario& s);

/// nullopt when the signals have no cap_pressure_pa, rod_pressure_pa and piston_force_n columns.
std::optional<ForceMetrics> ComputeForceMetrics(const SignalLog& signals,
                                                const std::optional<DwellWindow>& dwell);

}  // namespace hydroservo
