#pragma once
// The hybrid simulator: continuous plant, sampled or continuous controller, one run.

#include <functional>
#include <optional>
#include <string>

#include "control/processor_load.h"
#include "mcu/avr_targets.h"

#include "simulation/energy_balance.h"
#include "simulation/scenario.h"
#include "simulation/signal_log.h"
#include "simulation/signal_sink.h"
#include "simulation/simulation_error.h"
#include "simulation/solver_choice.h"
#include "simulation/solver_options.h"

namespace hydroservo {

/// A run and its story (Ceres' Solver::Summary): what it computed, and why and where it ended.
struct SimulationResult {
  /// On the output grid; empty when not recorded, or recorded into SimulateOptions::signal_sink
  /// (the rows went there, and the same rule holds for them). A run that stopped holds the rows up
  /// to the stop and a last one at the stop's time (the state there, not finite for
  /// kNonFiniteState).
  SignalLog signals;
  SolverCounters counters;  ///< up to the stop for a run that stopped
  EnergyBalance energy;     ///< over the run, up to the stop for a run that stopped
  SolverChoice
      solver;  ///< the method that ran (auto's choice) and the stiffness estimate behind it
  /// The emulated processor's cycles per sample when the firmware ran on it (target =
  /// "atmega328p"), else none.
  std::optional<ProcessorLoad> processor;
  TerminationStatus status = TerminationStatus::kCompleted;
  std::string message;      ///< a stop's SimulationError text (or the poll's); empty when completed
  double end_time_s = 0.0;  ///< the scenario's duration, or the time of the stop

  bool completed() const { return status == TerminationStatus::kCompleted; }
};

/// How to run a scenario: what to record and whom to tell (Drake's SimulatorConfig, a plain struct
/// with defaults).
struct SimulateOptions {
  /// false: the result's signals stay empty, for callers that need the counters alone (bench,
  /// searches); the stepping is the same either way.
  bool record_signals = true;
  /// When given (and record_signals), the rows go to it as the run makes them and the result's
  /// signals stay empty: the CLI streams signals.csv to disk this way (io/streamed_run.h).
  SignalSink* signal_sink = nullptr;
  /// When given, runs at every recorded output instant and may throw to stop the run (the
  /// Python module checks for Ctrl-C there, the CLI draws its progress line); it changes nothing
  /// else. Not called when signals are not recorded.
  std::function<void()> poll = {};
  /// What a run that cannot go on does. false: Simulate throws its SimulationError, and what the
  /// poll throws, as callers that need a whole run want. true: Simulate returns the result so
  /// far, its status, message and end time saying why and where it stopped (a poll that threw:
  /// kStoppedByUser, its message): sweeps record it per run.
  bool return_stopped_run = false;
  /// Where a firmware on the ATmega328P boots: given, the caller's MCUs, each ELF loaded once and
  /// rebooted per run (a sweep's worker, a test counting the loads); null, the run's own.
  AvrTargets* avr_targets = nullptr;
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
/// @throws std::invalid_argument for an invalid scenario; unless options.return_stopped_run,
///         SimulationError when the run diverges and whatever options.poll throws.
SimulationResult Simulate(const Scenario& scenario, const SimulateOptions& options = {});

}  // namespace hydroservo
