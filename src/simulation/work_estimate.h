#pragma once
// The work a run will take, known before it starts: a run that would never end (a sample period
// of 1e-12 s is about 14 hours) or fill the disk (1e5 s at output_step_s = 1e-3 s is a 10 GB
// signals.csv) is refused at once, with the estimate and the key that raises the
// cap (odeint's max_step_checker refuses too much work as it happens; this refuses it up front).

#include <cstddef>

namespace hydroservo {

class Plant;
struct Scenario;

/// signals.csv's bytes per field the estimate assumes: a shortest-round-trip double and its
/// separator ("-0.0012345678901234567," is 23; a time on the grid or a 0 far fewer).
inline constexpr double kEstimatedCsvBytesPerField = 20.0;

/// The default of Scenario::max_output_bytes: 1 GB of signals.csv, about 5 million rows of the
/// load-pressure plant. The CLI streams them to disk (io/streamed_run.h), holding the metrics'
/// columns only, a fifth of these bytes (230 MB at the cap); the library's Simulate holds the whole
/// log, about two fifths of them.
inline constexpr double kDefaultMaxOutputBytes = 1e9;

/// The default of Scenario::max_samples: 1e9 controller samples or rk4 steps, some minutes of a
/// run (a sample period of 1e-12 s, a trillion samples, would be about 14 hours).
inline constexpr double kDefaultMaxSamples = 1e9;

/// Counts as doubles: a period of 5e-324 s gives an infinite count rather than an overflow.
struct WorkEstimate {
  /// duration / sample period; 0 for a continuous controller. Each is a controller update and a
  /// stop of the integrator, if not a step.
  double controller_samples = 0.0;
  double steps_lower_bound = 0.0;  ///< rk4's duration / fixed_step_s; 0 for the adaptive methods
  double output_rows = 0.0;        ///< the output grid's instants, t = 0 included
  double output_bytes = 0.0;       ///< signals.csv, at kEstimatedCsvBytesPerField
};

/// The estimate for `s`, whose signals.csv has `columns` columns.
/// @pre s.duration_s and s.output_step_s are finite and > 0.
WorkEstimate EstimateWork(const Scenario& s, std::size_t columns);

/// signals.csv's columns for `plant`: t_s, reference_m, its states, command_v, its outputs (as
/// the simulator's log names them).
std::size_t SignalColumnCount(const Plant& plant);

/// @throws std::invalid_argument when the controller samples or rk4's steps exceed
///         `[simulation] max_samples` or the bytes `[simulation] max_output_bytes`, giving the
///         estimate, the keys it comes from and the way to raise the cap.
void RequireBoundedWork(const Scenario& s, const Plant& plant);

}  // namespace hydroservo
