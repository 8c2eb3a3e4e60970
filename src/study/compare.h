#pragma once
// The paper's claim checked on equal terms: each controller on the same plant, the same
// microcontroller and the same references (the 39 mm step and the press stroke).

#include <string>
#include <vector>

#include "simulation/metrics.h"
#include "simulation/simulator.h"

namespace hydroservo {

struct ComparisonRow {
  std::string controller;
  RunMetrics step;                ///< on the step
  RunMetrics press;               ///< on the press stroke
  double control_effort_v = 0.0;  ///< RMS valve command over the press stroke
  SignalLog step_signals, press_signals;
};

/// "pd" (the paper's), "pid", "statefb", "smc", "fl" (feedback linearization).
/// @throws std::invalid_argument for another name, listing the allowed ones.
ControllerOptions ControllerFor(const std::string& name, const Scenario& base);

/// Runs every controller in the base scenario's microcontroller (its sample period, delay and
/// PWM; the paper's when the base is not sampled).
std::vector<ComparisonRow> CompareControllers(const Scenario& base,
                                              const std::vector<std::string>& names);

}  // namespace hydroservo
