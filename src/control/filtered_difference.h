#pragma once
// Velocity from sampled positions, as the paper's microcontroller gets it: the backward
// difference through a first-order low-pass, v_k = a v_{k-1} + (1 - a) (y_k - y_{k-1}) / T with
// a = exp(-T / tau) (the exact discretization of the filter; tau = 0: the plain difference).

#include <cmath>
#include <cstddef>
#include <limits>

#include "control/discrete_state.h"

namespace hydroservo {

class FilteredDifference {
 public:
  /// Declares velocity_filter_previous_m (NaN before the first sample: no reading yet) and
  /// velocity_filter_m_s.
  FilteredDifference(double sample_period_s, double time_constant_s, DiscreteStateLayout& layout)
      : pole_(time_constant_s > 0.0 ? std::exp(-sample_period_s / time_constant_s) : 0.0),
        inverse_period_hz_(1.0 / sample_period_s),
        previous_(layout.Declare("velocity_filter_previous_m", "m",
                                 std::numeric_limits<double>::quiet_NaN())),
        velocity_(layout.Declare("velocity_filter_m_s", "m/s", 0.0)) {}
  /// The filtered velocity after sample y_m; 0 at the first sample.
  double Update(DiscreteState& x, double y_m) const {
    double& previous = x.values[previous_];
    double& velocity = x.values[velocity_];
    if (!std::isnan(previous))
      velocity = pole_ * velocity + (1.0 - pole_) * (y_m - previous) * inverse_period_hz_;
    previous = y_m;
    return velocity;
  }

 private:
  double pole_, inverse_period_hz_;
  std::size_t previous_, velocity_;
};

}  // namespace hydroservo
