#pragma once

#include <stdexcept>
#include <string>

#include "model/plant.h"

namespace hydroservo {

/// A run that cannot go on: the state diverged, the step size collapsed or the work limit was hit.
/// The message names the time, the state and the likely cause.
class SimulationError : public std::runtime_error {
 public:
  SimulationError(const std::string& what, double t_s, const Plant& plant, const StateVector& x,
                  const std::string& likely_cause);
  double time_s() const { return time_s_; }

 private:
  double time_s_;
};

}  // namespace hydroservo
