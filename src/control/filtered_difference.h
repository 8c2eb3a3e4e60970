#pragma once
// Velocity from sampled positions, as the paper's microcontroller gets it: the backward
// difference through a first-order low-pass, v_k = a v_{k-1} + (1 - a) (y_k - y_{k-1}) / T with
// a = exp(-T / tau) (the exact discretization of the filter; tau = 0: the plain difference).

#include <cmath>

namespace hydroservo {

class FilteredDifference {
 public:
  FilteredDifference(double sample_period_s, double time_constant_s)
      : pole_(time_constant_s > 0.0 ? std::exp(-sample_period_s / time_constant_s) : 0.0),
        inverse_period_hz_(1.0 / sample_period_s) {}
  /// The filtered velocity after sample y_m; 0 at the first sample.
  double Update(double y_m) {
    if (started_)
      velocity_ = pole_ * velocity_ + (1.0 - pole_) * (y_m - previous_) * inverse_period_hz_;
    started_ = true;
    previous_ = y_m;
    return velocity_;
  }

 private:
  double pole_, inverse_period_hz_;
  bool started_ = false;
  double previous_ = 0.0, velocity_ = 0.0;
};

}  // namespace hydroservo
