#include "model/servo_plant.h"

#include <algorithm>
#include <cmath>

namespace hydroservo {

ServoPlant::ServoPlant(const PlantParameters& parameters) : p_(parameters) {
  Validate(p_);
  c0_ = p_.discharge_coefficient * p_.area_gradient_m / std::sqrt(p_.density_kg_m3);
  pressure_gain_ = 4.0 * p_.bulk_modulus_pa / p_.total_volume_m3;
  we2_ = p_.valve_natural_frequency_rad_s * p_.valve_natural_frequency_rad_s;
  two_zeta_we_ = 2.0 * p_.valve_damping_ratio * p_.valve_natural_frequency_rad_s;
  spool_gain_m_per_v_ = p_.spool_gain_m_per_v();
  inv_mass_ = 1.0 / p_.mass_kg;
  p_cr2_ = p_.transition_pressure_pa * p_.transition_pressure_pa;
}

double ServoPlant::LoadFlow(double spool_position_m, double load_pressure_pa) const {
  const double drop_pa =
      p_.supply_pressure_pa - (spool_position_m >= 0.0 ? load_pressure_pa : -load_pressure_pa);
  // sqrt(sqrt(dp^2 + p_cr^2)) = (dp^2 + p_cr^2)^(1/4), two square roots are cheaper than pow.
  const double root = std::sqrt(std::sqrt(drop_pa * drop_pa + p_cr2_));
  return c0_ * spool_position_m * drop_pa / root;
}

double ServoPlant::FrictionForce(double velocity_m_s) const {
  // tanh(r) = (1 - e^-2|r|) / (1 + e^-2|r|) with the sign of r: one exp, cheaper than tanh's
  // expm1, and exact to rounding for the velocities that matter to friction.
  // Beyond |r| = 19, tanh(r) rounds to +-1.
  const double r = velocity_m_s / p_.friction_velocity_scale_m_s;
  double direction = std::copysign(1.0, r);
  if (std::abs(r) < 19.0) {
    const double e = std::exp(-2.0 * std::abs(r));
    direction *= (1.0 - e) / (1.0 + e);
  }
  double level = p_.coulomb_friction_n;
  if (p_.stribeck_excess_friction_n > 0.0) {
    const double rs = velocity_m_s / p_.stribeck_velocity_m_s;
    level += p_.stribeck_excess_friction_n * std::exp(-rs * rs);
  }
  return level * direction + p_.viscous_friction_n_s_per_m * velocity_m_s;
}

double ServoPlant::EndStopForce(double position_m, double velocity_m_s) const {
  const double over_m = std::abs(position_m) - p_.half_stroke_m;
  if (over_m <= 0.0) return 0.0;
  const double outward = position_m > 0.0 ? 1.0 : -1.0;
  // Damping proportional to penetration (Hunt-Crossley form) keeps the force continuous at contact.
  const double push_n = over_m * (p_.end_stop_stiffness_n_per_m +
                                  p_.end_stop_damping_n_s_per_m2 * outward * velocity_m_s);
  return -outward * std::max(push_n, 0.0);
}

double ServoPlant::SaturateCommand(double command_v) const {
  return std::clamp(command_v, -p_.max_command_v, p_.max_command_v);
}

void ServoPlant::Derivatives(const PlantState& x, double command_v, SpoolMode mode,
                             PlantState& dxdt) const {
  double spool_m = x[kSpool];
  if (mode == SpoolMode::kAtPositiveStop) spool_m = p_.max_spool_position_m;
  if (mode == SpoolMode::kAtNegativeStop) spool_m = -p_.max_spool_position_m;

  const double force_n = p_.piston_area_m2 * x[kLoadPressure] -
                         p_.spring_stiffness_n_per_m * x[kPosition] - FrictionForce(x[kVelocity]) +
                         EndStopForce(x[kPosition], x[kVelocity]);
  dxdt[kPosition] = x[kVelocity];
  dxdt[kVelocity] = force_n * inv_mass_;
  dxdt[kLoadPressure] = pressure_gain_ * (-p_.piston_area_m2 * x[kVelocity] -
                                          p_.leakage_m3_per_s_pa * x[kLoadPressure] +
                                          LoadFlow(spool_m, x[kLoadPressure]));
  if (mode == SpoolMode::kFree) {
    dxdt[kSpool] = x[kSpoolVelocity];
    dxdt[kSpoolVelocity] = we2_ * (spool_gain_m_per_v_ * SaturateCommand(command_v) - x[kSpool]) -
                           two_zeta_we_ * x[kSpoolVelocity];
  } else {
    dxdt[kSpool] = 0.0;
    dxdt[kSpoolVelocity] = 0.0;
  }
  dxdt[kControllerIntegral] = 0.0;
}

void ServoPlant::ShiftDerivativeForCommand(PlantState& dxdt, double old_v, double new_v,
                                           SpoolMode mode) const {
  if (mode != SpoolMode::kFree) return;
  dxdt[kSpoolVelocity] +=
      we2_ * spool_gain_m_per_v_ * (SaturateCommand(new_v) - SaturateCommand(old_v));
}

SpoolMode ServoPlant::Capture(PlantState& x) const {
  const bool positive = x[kSpool] > 0.0;
  x[kSpool] = positive ? p_.max_spool_position_m : -p_.max_spool_position_m;
  x[kSpoolVelocity] = 0.0;
  return positive ? SpoolMode::kAtPositiveStop : SpoolMode::kAtNegativeStop;
}

double ServoPlant::SpoolClearance(const PlantState& x) const {
  return p_.max_spool_position_m - std::abs(x[kSpool]);
}

double ServoPlant::StopHoldMargin(double command_v, SpoolMode mode) const {
  // The held spool's acceleration would be w_e^2 (k_u u - x4): it stays while that points outward.
  const double target_m = spool_gain_m_per_v_ * SaturateCommand(command_v);
  if (mode == SpoolMode::kAtPositiveStop) return target_m - p_.max_spool_position_m;
  if (mode == SpoolMode::kAtNegativeStop) return -p_.max_spool_position_m - target_m;
  return 0.0;
}

}  // namespace hydroservo
