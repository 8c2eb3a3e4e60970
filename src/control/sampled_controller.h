#pragma once
// A controller with a periodic discrete update (Drake's DeclarePeriodicDiscreteUpdateEvent): the
// microcontroller's sample, whose command the valve holds until the next one.

#include <optional>

#include "control/controller.h"
#include "control/processor_load.h"

namespace hydroservo {

class SampledController {
 public:
  virtual ~SampledController() = default;

  /// T > 0: sample k runs at t_k = k T.
  virtual double sample_period_s() const = 0;
  /// Sample k on the plant's signals at t_k; returns the command the valve gets from t_k on
  /// (after the controller's own output stage and delay line).
  virtual double Sample(long k, const ReferenceSample& r, const PlantSignals& y) = 0;
  /// The command the next sample will apply, when it is known already (a delay line holds it).
  virtual std::optional<double> NextCommand() const { return std::nullopt; }
  /// The cycles an emulated processor ran per sample so far (processor in the loop), else none.
  virtual std::optional<ProcessorLoad> processor_load() const { return std::nullopt; }
};

}  // namespace hydroservo
