#pragma once
// The hybrid simulator: continuous plant, sampled or continuous controller, one run.

#include <variant>

#include "control/continuous_pd.h"
#include "control/microcontroller_pd.h"
#include "control/sampled_law.h"
#include "model/parameters.h"
#include "model/servo_plant.h"
#include "sensors/potentiometer.h"
#include "simulation/reference.h"
#include "simulation/signal_log.h"
#include "simulation/solver_options.h"

namespace hydroservo {

/// Open loop: the valve command (V) follows a waveform; no feedback.
struct OpenLoopOptions {
  Reference command_v = Reference::Step({});
};

using ControllerOptions =
    std::variant<MicrocontrollerPdOptions, ContinuousPdOptions, OpenLoopOptions,
                 MicrocontrollerLawOptions, ContinuousLawOptions>;

/// Everything one run needs. A value: sweeps copy and change it.
struct Scenario {
  PlantParameters plant;
  PotentiometerOptions sensor;  ///< used by the microcontroller controller
  ControllerOptions controller;
  Reference reference = Reference::Step({0.0, 0.039, 0.0});  ///< position (m)
  PlantState initial_state{};  ///< at rest at mid-stroke, no load pressure, spool centred
  double duration_s = 1.0;
  double output_step_s = 1e-3;
  SolverOptions solver;

  /// @throws std::invalid_argument naming the field, its value and the rule.
  void Validate() const;
  bool closed_loop() const { return !std::holds_alternative<OpenLoopOptions>(controller); }
};

/// The paper's closed loop: "paper-5.2", microcontroller PD with Kp = 10 V/cm, Kd = 0.074
/// V/(cm/s) at 1 kHz with one sample of delay and 10-bit ADC and PWM, 39 mm step, 1 s.
Scenario DefaultScenario();

struct SimulationResult {
  SignalLog signals;  ///< empty when not recorded
  SolverCounters counters;
};

/// Runs the scenario. The hybrid step order, for a controller sampled every T:
///   for k = 0, 1, ...:  t_k = k T
///     1. measure the position at t_k (potentiometer, noise, ADC)
///     2. controller update; the command that leaves the delay line is held on [t_k, t_k+1)
///     3. integrate the plant to min(t_k+1, duration): stops exactly at spool-stop events,
///        outputs on the grid j * output_step_s by the integrator's interpolant
///   emit the final output.
/// A continuous controller is evaluated inside the right-hand side and the plant is integrated
/// between the reference's breakpoints. Deterministic: no clock, no global state; the noise
/// generator is seeded from the scenario.
/// @throws std::invalid_argument for an invalid scenario, SimulationError when the run diverges.
SimulationResult Simulate(const Scenario& scenario, bool record_signals = true);

}  // namespace hydroservo
