#pragma once
// One run's description: plant, sensor, controller, reference, solver. A value: sweeps copy and
// change it.

#include <string>
#include <variant>
#include <vector>

#include "control/continuous_pd.h"
#include "control/microcontroller_pd.h"
#include "control/press_cycle_controller.h"
#include "control/sampled_law.h"
#include "model/plant_kinds.h"
#include "model/supply_options.h"
#include "sensors/potentiometer.h"
#include "sensors/pressure_transducer.h"
#include "simulation/named_values.h"
#include "simulation/reference.h"
#include "simulation/solver_options.h"
#include "simulation/work_estimate.h"

namespace hydroservo {

/// Open loop: the valve command (V) follows a waveform; no feedback.
struct OpenLoopOptions {
  Reference command_v = Reference::Step({});
};

/// One alternative per `[controller] kind` family; simulation/components.cc makes the
/// Controller of each.
using ControllerOptions =
    std::variant<MicrocontrollerPdOptions, ContinuousPdOptions, OpenLoopOptions,
                 MicrocontrollerLawOptions, ContinuousLawOptions, PressCycleOptions>;

/// The microcontroller timing of a sampled kind (the _microcontroller kinds and press_cycle), null
/// for a continuous or open-loop one; each kind's descriptor answers (controller_descriptors.h).
const SampleTiming* SampleTimingOf(const ControllerOptions& c);

struct Scenario {
  PlantOptions plant;  ///< the paper's load-pressure plant unless the scenario says otherwise
  /// `[supply]`: what feeds the valve's P port, the plant's constant supply_pressure_pa unless
  /// the scenario gives a pump.
  SupplyOptions supply;
  /// The datasheet values `[plant]` gave for some of `plant`'s parameters, already applied: the
  /// writer gives them back while they still yield those parameters.
  CatalogInputs plant_catalog;
  PotentiometerOptions sensor;  ///< used by the microcontroller controllers
  /// `[pressure_sensors]`: the cap and rod chambers' transducers, read by press_cycle.
  PressureTransducerOptions pressure_sensors;
  ControllerOptions controller;
  Reference reference = Reference::Step({0.0, 0.039, 0.0});  ///< position (m)
  /// By state name (the plant's, then the controller's); unnamed states start at 0: at rest at
  /// mid-stroke, no load pressure, spool centred.
  NamedValues initial_state;
  double duration_s = 1.0;
  double output_step_s = 1e-3;
  /// The largest signals.csv a run may write, estimated before it starts
  /// (simulation/work_estimate.h): a longer run is refused unless this is raised.
  double max_output_bytes = kDefaultMaxOutputBytes;
  /// The most controller samples, and rk4 steps, a run may take, estimated before it starts: a
  /// run past [solver] max_steps stops with its result so far; one past this does not start.
  double max_samples = kDefaultMaxSamples;
  SolverOptions solver;

  /// The load-pressure plant's parameters, null for another plant kind.
  const PlantParameters* paper_plant() const { return std::get_if<PlantParameters>(&plant); }
  /// The load-pressure plant's parameters, for a job only that plant has (the paper's
  /// third-order reduction, its reproduction).
  /// @throws std::invalid_argument naming `job` and the plant kind otherwise.
  const PlantParameters& RequirePaperPlant(std::string_view job) const;
  PlantParameters& RequirePaperPlant(std::string_view job);

  /// Every check a run makes before it starts: builds the plant and the controller to check
  /// them together (components.h's MakeComponents, which a run calls instead).
  /// @throws std::invalid_argument naming the field, its value and the rule.
  void Validate() const;
  /// The checks of the options, given the plant they make (its spool and ranges): solver, output
  /// grid, a reference within the stroke, the controller's own options. Not the components'
  /// checks together (components.h's CheckRunStart).
  /// @throws std::invalid_argument naming the field, its value and the rule.
  void ValidateOptions(const Plant& plant) const;
  bool closed_loop() const { return !std::holds_alternative<OpenLoopOptions>(controller); }
  /// The controller samples the position through `sensor` (a microcontroller's ADC); a
  /// continuous or open-loop one reads it exactly or not at all.
  bool reads_position_sensor() const { return SampleTimingOf(controller) != nullptr; }
  /// The controller follows `reference` for the whole run, so tracking and step metrics measure
  /// it; press_cycle follows it on the approach alone (then its force and return ramp).
  bool tracks_reference() const {
    return closed_loop() && !std::holds_alternative<PressCycleOptions>(controller);
  }
};

/// What simulate and sweep warn of for a run of s, known before it runs: a plant value no real
/// servo press has (a likely unit slip, model/plausible_values.h), a gain the firmware drops or
/// moves by over 1 % ("firmware: ..."), an open-loop command past the valve's full opening, which
/// the plant clips (the record then holds values the run did not use).
std::vector<std::string> RunWarnings(const Scenario& s);

/// The paper's closed loop: "paper-5.2", microcontroller PD with Kp = 10 V/cm, Kd = 0.074
/// V/(cm/s) at 1 kHz with one sample of delay and 10-bit ADC and PWM, 39 mm step, 1 s.
Scenario DefaultScenario();

}  // namespace hydroservo
