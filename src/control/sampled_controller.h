#pragma once
// A controller with a periodic discrete update (Drake's DeclarePeriodicDiscreteUpdateEvent): the
// microcontroller's sample, whose command the valve holds until the next one. The controller is
// const during a run; its discrete state lives in a DiscreteState the run creates and passes in.

#include <optional>
#include <vector>

#include "control/controller.h"
#include "control/discrete_state.h"
#include "control/processor_load.h"

namespace hydroservo {

class SampledController {
 public:
  virtual ~SampledController() = default;

  /// T > 0: sample k runs at t_k = k T.
  virtual double sample_period_s() const = 0;
  /// The discrete states, declared at construction, in the order of DiscreteState::values.
  const std::vector<DiscreteStateInfo>& discrete_states() const { return layout_.states(); }
  /// The state before sample 0, which a run starts from.
  DiscreteState InitialState() const { return layout_.initial(); }
  /// Back to the initial state, for a rerun.
  void Reset(DiscreteState& x) const { x = layout_.initial(); }

  /// Sample k on the plant's signals at t_k, advancing the run's state x of this controller;
  /// returns the command the valve gets from t_k on (after the output stage and delay line).
  /// @pre x is InitialState() or a state that samples of this controller led to.
  virtual double Sample(long k, const ReferenceSample& r, const PlantSignals& y,
                        DiscreteState& x) const = 0;
  /// The command the next sample will apply, when it is known already (a delay line holds it).
  virtual std::optional<double> NextCommand(const DiscreteState& /*x*/) const {
    return std::nullopt;
  }
  /// The cycles an emulated processor ran per sample so far (processor in the loop), else none.
  virtual std::optional<ProcessorLoad> processor_load() const { return std::nullopt; }

 protected:
  /// Where a controller's constructor declares its states.
  DiscreteStateLayout& layout() { return layout_; }

 private:
  DiscreteStateLayout layout_;
};

}  // namespace hydroservo
