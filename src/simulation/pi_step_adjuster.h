#pragma once
// Proportional-integral step-size control for the adaptive one-step methods (dopri5, rosenbrock).

#include <algorithm>
#include <cmath>

namespace hydroservo {

/// Odeint step adjuster with proportional-integral control (Gustafsson; Hairer's DOPRI5 uses
/// beta = 0.04): the new step uses this step's error and the last accepted one's, which damps the
/// accept/reject cycles that plain error-per-step control falls into when the step is limited by
/// stability (here the hydraulic mode at w_h = 608 rad/s bounds dopri5 to about 5 ms).
class PiStepAdjuster {
 public:
  /// `exponent`: 1 / (the order of the local error the estimate measures): 1/5 for dopri5's
  /// 4th-order estimate, 1/4 for rosenbrock's 3rd-order one.
  explicit PiStepAdjuster(double exponent) : alpha_(exponent - 0.75 * kBeta) {}

  /// The step to retry a refused step of dt with, whose error norm was `error` (> 1).
  double decrease_step(double dt, double error, int /*error_order*/) {
    rejected_ = true;
    return dt * std::max(kMinFactor, kSafety * std::exp(-alpha_ * std::log(error)));
  }
  /// The step to follow an accepted step of dt with, whose error norm was `error` (<= 1).
  double increase_step(double dt, double error, int /*stepper_order*/) {
    // err^-alpha * err_previous^beta, as one exp of logs (pow costs twice as much).
    const double log_error = std::log(std::max(error, 1e-10));
    double factor = kSafety * std::exp(-alpha_ * log_error + kBeta * previous_log_error_);
    factor = std::clamp(factor, kMinFactor, kMaxFactor);
    if (rejected_) factor = std::min(factor, 1.0);  // no growth right after a rejection
    rejected_ = false;
    previous_log_error_ = log_error;
    return dt * factor;
  }
  /// The rest of odeint's step adjuster interface: no step size limit.
  bool check_step_size_limit(double) { return true; }
  double get_max_dt() { return 0.0; }

 private:
  static constexpr double kBeta = 0.04;
  static constexpr double kSafety = 0.9;
  static constexpr double kMinFactor = 0.2;
  static constexpr double kMaxFactor = 5.0;
  double alpha_;
  double previous_log_error_ = -9.21;  // log(1e-4)
  bool rejected_ = false;
};

}  // namespace hydroservo
