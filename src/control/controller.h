#pragma once
// The controller as a component: it owns its state (a PID's integral is the controller's, not the
// plant's) and declares a periodic discrete update, or continuous derivatives integrated with the
// plant. The simulator knows only this interface.

#include <optional>
#include <span>

#include "control/processor_load.h"
#include "model/plant.h"

namespace hydroservo {

/// The setpoint at an instant, with its first two derivatives for feedforward. A position (m) in
/// closed loop; the command itself (V) for the open-loop controller.
struct ReferenceSample {
  double value;
  double rate;
  double acceleration;
};

class Controller {
 public:
  virtual ~Controller() = default;

  /// > 0: a periodic discrete update every period (Sample); 0: evaluated continuously (Command).
  virtual double sample_period_s() const = 0;

  /// Sample k at t_k = k period on the plant's signals there; returns the command the valve gets
  /// from t_k on (after the controller's own output stage and delay line).
  virtual double Sample(long k, const ReferenceSample& r, const PlantSignals& y);
  /// The command the next sample will apply, when it is known already (a delay line holds it).
  virtual std::optional<double> NextCommand() const { return std::nullopt; }

  /// The continuous states the controller integrates with the plant.
  virtual std::span<const StateInfo> continuous_states() const { return {}; }
  /// The command of a continuous controller with its states xc.
  virtual double Command(const ReferenceSample& r, const PlantSignals& y,
                         std::span<const double> xc) const;
  /// d/dt of the continuous states.
  virtual void ContinuousDerivatives(const ReferenceSample& r, const PlantSignals& y,
                                     std::span<const double> xc, std::span<double> dxc) const;

  /// The cycles an emulated processor ran per sample so far (processor in the loop), else none.
  virtual std::optional<ProcessorLoad> processor_load() const { return std::nullopt; }
};

/// The index of a plant signal a controller or sensor needs.
/// @throws std::invalid_argument naming the controller, the signal and the plant's kind.
int RequireSignal(const Plant& plant, std::string_view signal, std::string_view needed_by);

}  // namespace hydroservo
