#pragma once
// The registry of plants and controllers: a scenario's `[plant]` and `[controller]` become the
// components the simulator runs. Adding a kind is a new file and an entry here, never an edit of
// the simulator.

#include <memory>
#include <vector>

#include "control/continuous_controller.h"
#include "control/sampled_controller.h"
#include "mcu/avr_targets.h"
#include "model/plant.h"
#include "simulation/scenario.h"

namespace hydroservo {

/// The plant of `[plant]` fed by `[supply]` (model/supplied_plant.h).
/// @throws std::invalid_argument when a parameter violates its rule.
std::unique_ptr<Plant> MakePlant(const Scenario& s);

/// The controller, sampled or continuous: exactly one of the two is set.
struct ControllerSetup {
  std::unique_ptr<SampledController> sampled = nullptr;
  std::unique_ptr<ContinuousController> continuous = nullptr;
  const Reference* setpoint;  ///< what it follows: the position reference, or the command (V)
};

/// A firmware on the ATmega328P boots on `targets`; without them (a build to check s, not to run
/// it) the firmware runs on the host in its place, the ELF checked as its load would check it
/// (CheckAvrFirmware) but not loaded: same options, same states, no boot.
/// @throws std::invalid_argument when the controller cannot run on this plant.
ControllerSetup MakeController(const Scenario& s, const Plant& plant,
                               AvrTargets* targets = nullptr);

/// The states integrated: the plant's, then a continuous controller's.
std::vector<StateInfo> IntegratedStates(const Plant& plant, const ControllerSetup& controller);

/// The scenario's initial values on those states, 0 where it names none.
/// @throws std::invalid_argument for a name no state has (listing the states) or a value that is
///         not finite.
StateVector InitialState(const Scenario& s, const std::vector<StateInfo>& states);
/// The same with the states the scenario leaves unnamed settled by the plant
/// (Plant::SettleUnnamedStates: a supply pressure at its static balance).
/// @throws std::invalid_argument as InitialState, or when the plant cannot settle them.
StateVector InitialState(const Scenario& s, const Plant& plant,
                         const std::vector<StateInfo>& states);
/// One absolute tolerance per state: the scenario's by name, else the state's default; times the
/// solver's absolute_tolerance_scale. Entries past the states are 1 (they stay 0 with no error).
/// @throws std::invalid_argument for a name no state has.
StateVector AbsoluteTolerances(const Scenario& s, const std::vector<StateInfo>& states);

/// Where a run starts and how closely it integrates each state.
struct RunStart {
  StateVector initial_state;       ///< InitialState
  StateVector absolute_tolerance;  ///< AbsoluteTolerances
};

/// The checks of the components with the rest of the scenario: the initial state by name, finite
/// and within the plant's bounds, the tolerances by name.
/// @throws std::invalid_argument naming the key, its value and the rule.
RunStart CheckRunStart(const Scenario& s, const Plant& plant, const std::vector<StateInfo>& states);

/// A run's plant and controller, built once and checked with the scenario: Scenario::Validate
/// builds them to check them, Simulate to run them.
struct Components {
  std::unique_ptr<Plant> plant;
  ControllerSetup control;
  std::vector<StateInfo> states;  ///< IntegratedStates(*plant, control)
  RunStart start;
};

/// The components of s after every check Scenario::Validate makes, in its order: the plant's
/// parameters, the options (Scenario::ValidateOptions), the controller on this plant, the states
/// (IntegratedStates), the start (CheckRunStart). `targets` as MakeController takes them: a run
/// passes them, a check not.
/// @throws std::invalid_argument naming the field, its value and the rule.
Components MakeComponents(const Scenario& s, AvrTargets* targets = nullptr);

}  // namespace hydroservo
