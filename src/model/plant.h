#pragma once
// The plant as a component (Drake's LeafSystem, reduced to what a servo plant needs): it declares
// its states, outputs and witness functions, and computes derivatives, outputs and its
// linearization. The integrator, the signal log, the CSV writer and the metrics know only this.

#include <array>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "model/power_terms.h"

namespace hydroservo {

class SpoolValve;
class SupplyUnit;

/// The integrated state: the plant's states first, then the controller's continuous states; a
/// run integrates the first state_count entries and no solver reads or writes past them (the
/// steppers carry those from the step's start). An inline capacity, not a run-sized heap buffer:
/// the state is a value the plant, the controllers, the steppers and the signal log pass, copy and
/// return on every step, and a fixed array keeps that free of allocation and of an indirection. 16
/// covers the largest run in view, a two-chamber plant (6) with a supply unit (up to 4) and a
/// controller's continuous states (2), with margin; a run beyond it is refused by name
/// (IntegratedStates in simulation/components.cc). The arithmetic never runs over the capacity:
/// only the copies of a whole state grow with it.
inline constexpr std::size_t kMaxStates = 16;
using StateVector = std::array<double, kMaxStates>;

/// A declared state: its name as scenario keys and CSV columns spell it, its unit, and the
/// absolute tolerance the adaptive solver uses unless the scenario sets one (near the state's
/// noise level, as CVODE advises).
struct StateInfo {
  std::string_view name;
  std::string_view unit;
  double default_absolute_tolerance;
};

/// A named output beyond the states (a flow, a force), computed from the state. The plant's
/// signals are its states followed by these.
struct OutputInfo {
  std::string_view name;
  std::string_view unit;
};

/// The discrete mode of a plant (which of its contacts hold): 0 is the plant's free mode.
using PlantMode = int;

/// A witness function of the current mode. The integrator locates the instant where it goes from
/// positive to non-positive inside a step (never from exactly zero at the step's start) and then
/// applies the plant's reset map for it.
struct WitnessInfo {
  std::string_view description;
  /// The value depends on the command (a held spool's release): it is watched inside a step only
  /// while the command varies there, and checked at once whenever the command jumps.
  bool depends_on_command;
  /// The plant can give the value's rate: a witness positive at both ends of a step whose rate
  /// turns from negative to positive inside it is checked at the turning point too (a spool that
  /// grazes its stop between two steps' ends).
  bool has_rate;
};

struct PlantJacobian;  // model/plant_jacobian.h, which parses Eigen

/// A state the model cannot be in (a pressure far outside its bounds): what and a likely cause.
struct StateProblem {
  std::string what;
  std::string hint;
};

/// What the components around a plant need of it: the stroke a position sensor spans, the
/// supply pressure a pressure transducer spans.
struct PlantRanges {
  double half_stroke_m;
  double supply_pressure_pa;
  double max_command_v;         ///< the command that opens the valve fully
  double max_spool_position_m;  ///< the spool's stop
};

class Plant {
 public:
  virtual ~Plant() = default;

  /// The `[plant] kind` name: "load_pressure", "two_chamber".
  virtual std::string_view kind() const = 0;
  virtual std::span<const StateInfo> states() const = 0;
  virtual std::span<const OutputInfo> outputs() const = 0;
  virtual PlantRanges ranges() const = 0;

  /// dx/dt (the plant's states only) for a command held at command_v, in `mode`.
  virtual void Derivatives(double t_s, const StateVector& x, double command_v, PlantMode mode,
                           StateVector& dxdt) const = 0;
  /// Output `output` of outputs() at a state.
  virtual double Output(int output, double t_s, const StateVector& x, PlantMode mode) const = 0;

  /// Turns dx/dt under command old_v into dx/dt under new_v at the same state, when the command
  /// enters affinely (a sampled controller's new command then needs no fresh evaluation).
  virtual void ShiftDerivativeForCommand(StateVector& dxdt, double old_v, double new_v,
                                         PlantMode mode) const = 0;

  virtual std::span<const WitnessInfo> witnesses(PlantMode mode) const = 0;
  virtual double WitnessValue(int witness, const StateVector& x, double command_v,
                              PlantMode mode) const = 0;
  /// d/dt of WitnessValue along the state, for the witnesses with has_rate.
  virtual double WitnessRate(int witness, const StateVector& x, PlantMode mode) const = 0;
  /// The reset map of a triggered witness: changes the state in place, returns the new mode.
  virtual PlantMode Reset(int witness, StateVector& x, PlantMode mode) const = 0;
  /// The mode of an initial state (a spool that starts on its stop is held), the state set onto
  /// the contact.
  virtual PlantMode InitialMode(StateVector& x) const = 0;

  /// The servo valve's spool, whose two states the held command alone drives, linearly: an
  /// integrator may advance them in closed form between command changes instead of stepping them
  /// (a spool far faster than the hydraulics then costs nothing). Its witnesses come first in
  /// witnesses(mode), and free is mode 0. nullptr when the plant has none.
  virtual const SpoolValve* spool() const { return nullptr; }

  /// The energy balance's power terms at a state (model/power_terms.h), W; none by default.
  virtual PowerTerms Powers(double /*t_s*/, const StateVector& /*x*/, PlantMode /*mode*/) const {
    return {};
  }
  /// The energies the plant stores at a state (J); none by default.
  virtual StoredEnergies Stored(const StateVector& /*x*/) const { return {}; }
  /// The supply unit feeding the valve (model/supplied_plant.h), whose states follow the
  /// plant's; nullptr for an ideal constant supply.
  virtual const SupplyUnit* supply() const { return nullptr; }

  /// Sets the states a scenario leaves unnamed (named[i] false) that start where the rest of the
  /// state puts them rather than at 0: a supply pressure at its static balance.
  virtual void SettleUnnamedStates(StateVector& /*x*/, std::span<const bool> /*named*/) const {}

  /// Where the right-hand side has a kink, its Jacobian jumping: a contact (an end stop, a
  /// workpiece) starting or ending. KinkValue changes sign there and is continuous across it. A
  /// one-step implicit method, whose Jacobian holds on one side only, crosses one in a sliver of
  /// a step.
  virtual int kink_count() const { return 0; }
  virtual double KinkValue(int /*kink*/, const StateVector& /*x*/) const { return 1.0; }

  /// Derivatives depends on t_s itself, not only through the state and the command (an external
  /// force table): a Rosenbrock step then needs d(dx/dt)/dt.
  virtual bool time_varying() const { return false; }

  /// d(dx/dt)/dx and d(dx/dt)/du in the free mode at (x, command_v), by automatic
  /// differentiation of the same right-hand side Derivatives runs.
  virtual PlantJacobian Linearize(double t_s, const StateVector& x, double command_v) const = 0;
  /// Takes the friction's tanh smoothing (friction.h's SmoothingSlope) out of a Jacobian of
  /// Linearize at x, for a model to design and check a controller on: the solvers need the
  /// smoothed right-hand side's own slope, a design the physics' (a Coulomb force has none).
  virtual void RemoveFrictionSmoothing(PlantJacobian& j, const StateVector& x) const = 0;

  /// @throws std::invalid_argument naming the state, its value and its bounds when an initial
  /// state lies outside what the plant allows (beyond the stroke or the spool's stops).
  virtual void ValidateInitialState(const StateVector& x) const = 0;
  /// A problem with a finite state, checked after every step; nullopt when there is none.
  virtual std::optional<StateProblem> CheckState(const StateVector& x) const = 0;

  /// Index of a state by name, -1 when the plant has none of that name.
  int StateIndex(std::string_view name) const;
  /// Index of a signal (the states, then the outputs) by name, -1 when there is none.
  int SignalIndex(std::string_view name) const;
  /// Signal `signal`: a state's value or an output.
  double Signal(int signal, double t_s, const StateVector& x, PlantMode mode) const;
};

/// The plant's signals at one instant, as a controller or a sensor reads them.
struct PlantSignals {
  const Plant* plant;
  double t_s;
  const StateVector* x;
  PlantMode mode;
  double operator()(int signal) const { return plant->Signal(signal, t_s, *x, mode); }
};

}  // namespace hydroservo
