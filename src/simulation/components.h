#pragma once
// The registry of plants and controllers: a scenario's `[plant]` and `[controller]` become the
// components the simulator runs. Adding a kind is a new file and an entry here, never an edit of
// the simulator.

#include <memory>
#include <vector>

#include "control/continuous_controller.h"
#include "control/sampled_controller.h"
#include "model/plant.h"
#include "simulation/scenario.h"

namespace hydroservo {

/// @throws std::invalid_argument when a parameter violates its rule.
std::unique_ptr<Plant> MakePlant(const Scenario& s);

/// The controller, sampled or continuous: exactly one of the two is set.
struct ControllerSetup {
  std::unique_ptr<SampledController> sampled = nullptr;
  std::unique_ptr<ContinuousController> continuous = nullptr;
  const Reference* setpoint;  ///< what it follows: the position reference, or the command (V)
};

/// @throws std::invalid_argument when the controller cannot run on this plant.
ControllerSetup MakeController(const Scenario& s, const Plant& plant);

/// The states integrated: the plant's, then a continuous controller's.
std::vector<StateInfo> IntegratedStates(const Plant& plant, const ControllerSetup& controller);

/// The scenario's initial values on those states, 0 where it names none.
/// @throws std::invalid_argument for a name no state has (listing the states) or a value that is
///         not finite.
StateVector InitialState(const Scenario& s, const std::vector<StateInfo>& states);
/// One absolute tolerance per state: the scenario's by name, else the state's default; times the
/// solver's absolute_tolerance_scale. Entries past the states are 1 (they stay 0 with no error).
/// @throws std::invalid_argument for a name no state has.
StateVector AbsoluteTolerances(const Scenario& s, const std::vector<StateInfo>& states);

}  // namespace hydroservo
