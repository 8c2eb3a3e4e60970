#pragma once
// Figures of merit of one run, with the definitions of MATLAB's stepinfo and python-control's
// step_info: rise time 10-90 % and settling time 2 % of the response's own final change.

#include <optional>
#include <string>

#include "simulation/reference.h"
#include "simulation/signal_log.h"

namespace hydroservo {

struct StepMetricOptions {
  double rise_low = 0.1;  ///< RiseTimeLimits
  double rise_high = 0.9;
  double settling_threshold = 0.02;  ///< SettlingTimeThreshold
};

/// A limit cycle: the position still swings about its mean at the end of the run, its swings not
/// decaying (the later half of the window's amplitude at least half the earlier half's).
struct SustainedOscillation {
  double amplitude_m;   ///< half the peak-to-peak swing over the window
  double frequency_hz;  ///< from the window's crossings of the mean
  double mean_m;        ///< the position the swing is centred on
};

/// The coarsest output grid the metrics are measured on (s): the valve's motion (w_e = 103 rad/s)
/// and a sampled controller's steps need it; a coarser grid withholds every metric but the final
/// position.
inline constexpr double kCoarsestMetricsGridS = 1e-3;

struct RunMetrics {
  // Step metrics: present for a step reference in closed loop. A response that ends in a
  // sustained oscillation wider than the settling band has no settling time, and its final value
  // is the oscillation's mean.
  std::optional<double> rise_time_s;
  std::optional<double> settling_time_s;            ///< from the step instant
  std::optional<SustainedOscillation> oscillation;  ///< over the last quarter after the step
  /// The run ended before the step response settled (it must stay in its band for the last tenth
  /// of the time after the step, and the means of the last two tenths differ by at most a quarter
  /// of the band): rise, settling, overshoot and steady-state error are withheld.
  bool unsettled = false;
  /// The output grid is coarser than kCoarsestMetricsGridS: peaks (NaN) and step, tracking metrics
  /// (empty) are withheld.
  bool coarse_grid = false;
  std::optional<double> overshoot_percent;
  std::optional<double> steady_state_error_m;  ///< target minus final position
  double peak_speed_m_s = 0.0;                 ///< NaN when withheld (coarse_grid)
  double max_abs_load_pressure_pa = 0.0;       ///< NaN when withheld (coarse_grid)
  double final_position_m = 0.0;
  // Tracking metrics: present in closed loop.
  std::optional<double> rms_tracking_error_m;
  std::optional<double> max_tracking_error_m;
};

/// What a step response came to: "settled" (a settling time), "oscillating" (a sustained
/// oscillation wider than the settling band), "unsettled" (RunMetrics::unsettled: not in its band
/// for good before the run's last tenth); "" when the run had no step to judge (`step` false, a
/// step of no height) or a grid too coarse for the metrics.
std::string StepVerdict(const RunMetrics& m, bool step);

/// A sustained oscillation of the position (as RunMetrics::oscillation) over the later half of
/// the rows after `after_s`, wider than floor_m; nullopt when there is none.
std::optional<SustainedOscillation> FinalOscillation(const SignalLog& signals, double after_s,
                                                     double floor_m);

/// @pre signals is non-empty and on an increasing time grid.
RunMetrics ComputeMetrics(const SignalLog& signals, const Reference& reference, bool closed_loop,
                          const StepMetricOptions& options = {});

}  // namespace hydroservo
