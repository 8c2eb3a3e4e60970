#pragma once
// What drives the valve during one integration interval.

#include "model/plant.h"

namespace hydroservo {

/// A controller evaluated continuously, on the integrated state: its command, and the
/// derivatives of its own states (stored after the plant's).
class ContinuousCommand {
 public:
  virtual ~ContinuousCommand() = default;
  virtual double Command(double t_s, const StateVector& x, PlantMode mode) const = 0;
  virtual void Derivatives(double t_s, const StateVector& x, PlantMode mode,
                           StateVector& dxdt) const = 0;
};

/// The valve command over one interval: held by a sampled controller, or a continuous one.
struct CommandLaw {
  double held_v = 0.0;
  const ContinuousCommand* continuous = nullptr;

  double Command(double t_s, const StateVector& x, PlantMode mode) const {
    return continuous ? continuous->Command(t_s, x, mode) : held_v;
  }
  void ControllerDerivatives(double t_s, const StateVector& x, PlantMode mode,
                             StateVector& dxdt) const {
    if (continuous) continuous->Derivatives(t_s, x, mode, dxdt);
  }
  /// False when the command is constant over the interval (no need to watch it inside a step).
  bool varies() const { return continuous != nullptr; }
};

}  // namespace hydroservo
