#pragma once
// The paper's PD law in continuous time, on the true position and velocity.

namespace hydroservo {

/// u = sat(Kp (r - x) - Kd v), run as the continuous PID with Ki = 0: the derivative acts on the
/// measured motion, not on the reference, so a reference step gives no derivative kick.
struct ContinuousPdOptions {
  double kp_v_per_m = 1000.0;    ///< 10 V/cm, the gain of the paper's experiments
  double kd_v_s_per_m = 7.4;     ///< 0.074 V/(cm/s)
  double output_limit_v = 10.0;  ///< saturation of the valve amplifier

  /// @throws std::invalid_argument naming the field, its value and the rule.
  void Validate() const;
};

}  // namespace hydroservo
