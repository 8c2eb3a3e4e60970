#pragma once
// A controller evaluated continuously on the plant's signals (Drake's DoCalcTimeDerivatives):
// its command varies within a step, and its own states are integrated with the plant's.

#include <span>

#include "control/controller.h"

namespace hydroservo {

class ContinuousController {
 public:
  virtual ~ContinuousController() = default;

  /// The continuous states the controller integrates with the plant, stored after the plant's.
  virtual std::span<const StateInfo> continuous_states() const { return {}; }
  /// The command with the controller's states xc.
  virtual double Command(const ReferenceSample& r, const PlantSignals& y,
                         std::span<const double> xc) const = 0;
  /// d/dt of the continuous states (nothing to write for a controller without states).
  virtual void ContinuousDerivatives(const ReferenceSample& /*r*/, const PlantSignals& /*y*/,
                                     std::span<const double> /*xc*/,
                                     std::span<double> /*dxc*/) const {}
};

}  // namespace hydroservo
