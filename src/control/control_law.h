#pragma once
// Controllers beyond the paper's PD, as laws of the reference and the measured signals. Each is
// usable in the microcontroller form (sampled, delayed, quantized: control/sampled_law.h) and in
// continuous form on the true signals (a PID's integral is then a state integrated with the plant).

#include <string>

#include "model/parameters.h"

namespace hydroservo {

enum class LawKind { kPid, kStateFeedback, kSlidingMode, kFeedbackLinearization };
enum class AntiWindup { kNone, kClamping, kBackCalculation };

/// "pid", "state_feedback", "sliding_mode", "feedback_linearization".
std::string ToString(LawKind k);

struct LawOptions {
  LawKind kind = LawKind::kPid;
  double output_limit_v = 10.0;
  // PID: u = Kp e + I - Kd v + feedforward, the derivative on the measured velocity.
  double kp_v_per_m = 1000.0;
  double ki_v_per_m_s = 2000.0;
  double kd_v_s_per_m = 7.4;
  AntiWindup anti_windup = AntiWindup::kClamping;
  double tracking_time_s = 0.02;  ///< back-calculation: the integral tracks u_sat - u in Tt
  // Feedforward from the reference trajectory (PID and state feedback).
  double velocity_feedforward_v_s_per_m = 0.0;  ///< 1 / K_v cancels the cylinder's lag
  double acceleration_feedforward_v_s2_per_m = 0.0;
  // State feedback: u = Kx (r - x) - Kv v - Kp P_L (+ feedforward).
  double kx_v_per_m = 0.0, kv_v_s_per_m = 0.0, kpl_v_per_pa = 0.0;
  // Sliding mode on s = (r' - v) + lambda (r - x): u = (r' + lambda e) / K_v + K sat(s / phi).
  double lambda_per_s = 11.0;
  double switching_gain_v = 1.0;
  double boundary_layer_m_s = 0.005;
  double velocity_gain_m_s_per_v = 0.011;  ///< K_v of the third-order form (linearization)
  // Feedback linearization through the orifice: the speed v* = r' + k (r - x) needs the load
  // flow A v* + C_tm P_L, which eq. 4 turns into a spool position and a command.
  double linearization_gain_per_s = 11.0;

  /// @throws std::invalid_argument naming the field, its value and the rule.
  void Validate() const;
};

struct LawInput {
  double reference_m, reference_rate_m_s, reference_acceleration_m_s2;
  double position_m, velocity_m_s, load_pressure_pa;
};

/// The controller's memory (the PID's integral), owned by the caller.
struct LawState {
  double integral_v = 0.0;
};

/// The rate of the PID's integral term (V/s) in continuous form: IntegralRateVPerS
/// (control/anti_windup.h) on the command with that integral.
double PidIntegralRate(const LawOptions& o, const LawInput& in, double integral_v);

/// The command (V, saturated) with the memory s. `p`: the paper plant's parameters, which
/// feedback linearization inverts (null for another plant: that law is then refused at
/// construction). The continuous PID integrates PidIntegralRate with the plant.
double LawCommand(const LawOptions& o, const PlantParameters* p, const LawState& s,
                  const LawInput& in);

/// One sample of a sampled law: LawCommand, then the PID's integral advanced by its rate over the
/// sample period (explicit Euler, as the microcontroller sums it).
double SampleLaw(const LawOptions& o, const PlantParameters* p, LawState& s, const LawInput& in,
                 double sample_period_s);

/// Sensible gains for a plant: the state-feedback gains by pole placement on the linearized
/// position-velocity-pressure model (the valve taken as static) for poles `poles_rad_s`, the
/// velocity gain K_v and velocity feedforward 1 / K_v from the linearization at rest.
LawOptions DesignLaw(LawKind kind, const PlantParameters& p);

}  // namespace hydroservo
