#include "model/spool_valve.h"

#include <cmath>

namespace hydroservo {
namespace {

constexpr WitnessInfo kStopReached{"the spool reaches its stop", false, true};
constexpr WitnessInfo kStopReleased{"the command pulls the spool off its stop", true, false};

}  // namespace

SpoolValve::SpoolValve(const SpoolDynamics& d, int position_index)
    : d_(d),
      index_(position_index),
      we2_(d.natural_frequency_rad_s * d.natural_frequency_rad_s),
      two_zeta_we_(2.0 * d.damping_ratio * d.natural_frequency_rad_s),
      gain_m_per_v_(d.max_spool_position_m / d.max_command_v) {}

void SpoolValve::ShiftDerivativeForCommand(StateVector& dxdt, double old_v, double new_v,
                                           PlantMode mode) const {
  if (mode != kSpoolFree) return;
  dxdt[index_ + 1] += we2_ * gain_m_per_v_ * (SaturateCommand(new_v) - SaturateCommand(old_v));
}

void SpoolValve::Advance(StateVector& x, double command_v, PlantMode mode, double dt_s) const {
  if (mode != kSpoolFree || dt_s <= 0.0) return;
  // exp(A t) for A = [0 1; -w^2 -2a], a = zeta w: e^{-a t} (c I + s (A + a I)), where
  // (A + a I)^2 = (a^2 - w^2) I gives c = cos(b t), s = sin(b t) / b with b^2 = w^2 - a^2
  // (cosh and sinh when overdamped; 1 and t when critically damped).
  const double a = 0.5 * two_zeta_we_;
  const double b2 = we2_ - a * a;
  double c = 0.0, s = 0.0;  // both times e^{-a t}
  if (b2 > 0.0) {
    const double b = std::sqrt(b2), decay = std::exp(-a * dt_s);
    c = decay * std::cos(b * dt_s);
    s = decay * std::sin(b * dt_s) / b;
  } else if (b2 == 0.0) {
    c = std::exp(-a * dt_s);
    s = c * dt_s;
  } else {
    const double beta = std::sqrt(-b2);
    if (beta * dt_s < 1.0) {  // sinh itself: no cancellation, and e^{-a t} cannot overflow here
      const double decay = std::exp(-a * dt_s);
      c = decay * std::cosh(beta * dt_s);
      s = decay * std::sinh(beta * dt_s) / beta;
    } else {  // as two decaying exponentials: cosh alone would overflow for a long dt
      const double slow = std::exp((beta - a) * dt_s), fast = std::exp(-(beta + a) * dt_s);
      c = 0.5 * (slow + fast);
      s = 0.5 * (slow - fast) / beta;
    }
  }
  const int i = index_;
  const double target_m = gain_m_per_v_ * SaturateCommand(command_v);
  const double e = x[i] - target_m, v = x[i + 1];
  x[i] = target_m + (c + a * s) * e + s * v;
  x[i + 1] = -we2_ * s * e + (c - a * s) * v;
}

double SpoolValve::ResponseTime_s() const {
  const double a = 0.5 * two_zeta_we_, b2 = we2_ - a * a;
  return b2 >= 0.0 ? 1.0 / d_.natural_frequency_rad_s : 1.0 / (a + std::sqrt(-b2));
}

std::span<const WitnessInfo> SpoolValve::witnesses(PlantMode mode) const {
  return {mode == kSpoolFree ? &kStopReached : &kStopReleased, 1};
}

double SpoolValve::WitnessValue(const StateVector& x, double command_v, PlantMode mode) const {
  return mode == kSpoolFree ? Clearance(x) : HoldMargin(command_v, mode);
}

double SpoolValve::WitnessRate(const StateVector& x, PlantMode mode) const {
  if (mode != kSpoolFree) return 0.0;
  // d/dt (x_v,max - |x_v|) = -sgn(x_v) x_v'.
  return x[index_] >= 0.0 ? -x[index_ + 1] : x[index_ + 1];
}

PlantMode SpoolValve::Reset(StateVector& x, PlantMode mode) const {
  if (mode != kSpoolFree) return kSpoolFree;
  const bool positive = x[index_] > 0.0;
  x[index_] = positive ? d_.max_spool_position_m : -d_.max_spool_position_m;
  x[index_ + 1] = 0.0;
  return positive ? kSpoolAtPositiveStop : kSpoolAtNegativeStop;
}

PlantMode SpoolValve::InitialMode(StateVector& x) const {
  return Clearance(x) <= 0.0 ? Reset(x, kSpoolFree) : kSpoolFree;
}

double SpoolValve::Clearance(const StateVector& x) const {
  return d_.max_spool_position_m - std::abs(x[index_]);
}

double SpoolValve::HoldMargin(double command_v, PlantMode mode) const {
  // The held spool's acceleration would be w_e^2 (k_u u - x_v): it stays while that points outward.
  const double target_m = gain_m_per_v_ * SaturateCommand(command_v);
  if (mode == kSpoolAtPositiveStop) return target_m - d_.max_spool_position_m;
  if (mode == kSpoolAtNegativeStop) return -d_.max_spool_position_m - target_m;
  return 0.0;
}

}  // namespace hydroservo
