#pragma once
// The hybrid simulator: continuous plant, sampled or continuous controller, one run.

#include <functional>
#include <optional>

#include "control/processor_load.h"

#include "simulation/scenario.h"
#include "simulation/signal_log.h"
#include "simulation/solver_choice.h"
#include "simulation/solver_options.h"

namespace hydroservo {

struct SimulationResult {
  SignalLog signals;  ///< empty when not recorded
  SolverCounters counters;
  SolverChoice
      solver;  ///< the method that ran (auto's choice) and the stiffness estimate behind it
  /// The emulated processor's cycles per sample when the firmware ran on it (target =
  /// "atmega328p"), else none.
  std::optional<ProcessorLoad> processor;
};

/// How to run a scenario: what to record and whom to tell (Drake's SimulatorConfig, a plain struct
/// with defaults).
struct SimulateOptions {
  /// false: the result's signals stay empty, for callers that need the counters alone (bench,
  /// searches); the stepping is the same either way.
  bool record_signals = true;
  /// When given, runs at every recorded output instant and may throw to stop the run (the
  /// Python module checks for Ctrl-C there, the CLI draws its progress line); it changes nothing
  /// else. Not called when signals are not recorded.
  std::function<void()> poll = {};
};

/// Runs the scenario. The hybrid step order, for a controller sampled every T:
///   for k = 0, 1, ...:  t_k = k T
///     1. the controller reads the plant's signals at t_k through its sensors
///     2. controller update; the command that leaves its delay line is held on [t_k, t_k+1)
///     3. integrate the plant to min(t_k+1, duration): stops exactly at witness events (the
///        spool stop), outputs on the grid j * output_step_s by the integrator's interpolant
///   emit the final output.
/// A continuous controller is evaluated inside the right-hand side, its states integrated after
/// the plant's, between the setpoint's breakpoints. Deterministic: no clock, no global state; the
/// noise generators are seeded from the scenario.
/// @throws std::invalid_argument for an invalid scenario, SimulationError when the run diverges,
///         and whatever options.poll throws.
SimulationResult Simulate(const Scenario& scenario, const SimulateOptions& options = {});

}  // namespace hydroservo
