#pragma once
// Open loop: the valve command follows the scenario's waveform, with no feedback.

#include "control/continuous_controller.h"

namespace hydroservo {

/// The setpoint it is given is the command itself (V).
class OpenLoopController final : public ContinuousController {
 public:
  double Command(const ReferenceSample& r, const PlantSignals& /*y*/,
                 std::span<const double> /*xc*/) const override {
    return r.value;
  }
};

}  // namespace hydroservo
