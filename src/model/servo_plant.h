#pragma once
// The paper's 5-state valve-cylinder-load model (DESIGN.md section 2).

#include <array>

#include "model/parameters.h"

namespace hydroservo {

/// x1 position (m, 0 at mid-stroke), x2 velocity (m/s), x3 load pressure P_L (Pa),
/// x4 spool position (m), x5 spool velocity (m/s); and x6, the integral term (V) of a continuous
/// PID, integrated with the plant (the plant leaves its derivative to the controller).
using PlantState = std::array<double, 6>;
enum StateIndex {
  kPosition = 0,
  kVelocity = 1,
  kLoadPressure = 2,
  kSpool = 3,
  kSpoolVelocity = 4,
  kControllerIntegral = 5
};

/// Whether the spool moves freely or is held at one of its stops (an inelastic stop).
enum class SpoolMode { kFree, kAtPositiveStop, kAtNegativeStop };

/// The plant as a const block: parameters in, derivatives and flows out. Holds no run state.
class ServoPlant {
 public:
  /// @throws std::invalid_argument when a parameter violates its rule.
  explicit ServoPlant(const PlantParameters& parameters);

  const PlantParameters& parameters() const { return p_; }

  /// Load flow Q_L (m^3/s) of eq. 4 with the pressure drop's root regularized below
  /// transition_pressure_pa: sqrt(dp) becomes dp / (dp^2 + p_cr^2)^(1/4), which is continuous
  /// with a finite slope at dp = 0 and flows backwards when dp < 0 (as the real valve does when
  /// P_L would exceed P_s), so P_L stays within [-P_s, P_s].
  double LoadFlow(double spool_position_m, double load_pressure_pa) const;

  /// Friction F_f(v) (N): Coulomb and Stribeck terms smoothed by tanh(v / v_s), plus viscous.
  double FrictionForce(double velocity_m_s) const;

  /// Force (N) of the piston end stops beyond +-half_stroke_m: Hunt-Crossley contact,
  /// F = delta (k + lambda v_in) for penetration delta, so the force is continuous at contact and
  /// never pulls the piston into the stop.
  double EndStopForce(double position_m, double velocity_m_s) const;

  /// dx/dt for a command held at `command_v` (saturated at +-max_command_v).
  void Derivatives(const PlantState& x, double command_v, SpoolMode mode, PlantState& dxdt) const;

  /// Turns dx/dt under command old_v into dx/dt under new_v at the same state: the command enters
  /// the model affinely and in the spool's acceleration alone, so a sampled controller's new
  /// command needs no fresh right-hand-side evaluation.
  void ShiftDerivativeForCommand(PlantState& dxdt, double old_v, double new_v,
                                 SpoolMode mode) const;

  /// Mode after the spool reached a stop moving outward: kAtPositiveStop or kAtNegativeStop,
  /// with the state set onto the stop (x4 = +-x_v,max, x5 = 0).
  SpoolMode Capture(PlantState& x) const;

  /// Signed distance (m) of the spool from the nearer stop: positive while free inside the stops.
  double SpoolClearance(const PlantState& x) const;

  /// Non-negative while a held spool is pushed into (or rests on) its stop by the command; the
  /// spool is released the instant it becomes negative, when its acceleration points inward.
  double StopHoldMargin(double command_v, SpoolMode mode) const;

  double SaturateCommand(double command_v) const;

 private:
  PlantParameters p_;
  double c0_;             // Cd w / sqrt(rho)
  double pressure_gain_;  // 4 beta_e / V_t
  double we2_;            // w_e^2
  double two_zeta_we_;    // 2 zeta w_e
  double spool_gain_m_per_v_;
  double inv_mass_;
  double p_cr2_;  // p_cr^2
};

}  // namespace hydroservo
