#include "model/spool_valve.h"

#include <cassert>
#include <cmath>
#include <limits>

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
      gain_m_per_v_(d.max_spool_position_m / d.max_command_v),
      decay_per_s_(d.damping_ratio * d.natural_frequency_rad_s),
      b2_per_s2_(we2_ - decay_per_s_ * decay_per_s_),
      response_time_s_(b2_per_s2_ >= 0.0 ? 1.0 / d.natural_frequency_rad_s
                                         : 1.0 / (decay_per_s_ + std::sqrt(-b2_per_s2_))),
      half_damped_period_s_(b2_per_s2_ > 0.0 ? M_PI / std::sqrt(b2_per_s2_)
                                             : std::numeric_limits<double>::infinity()) {}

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
  const double a = decay_per_s_;
  double c = 0.0, s = 0.0;  // both times e^{-a t}
  if (b2_per_s2_ > 0.0) {
    const double b = std::sqrt(b2_per_s2_), decay = std::exp(-a * dt_s);
    c = decay * std::cos(b * dt_s);
    s = decay * std::sin(b * dt_s) / b;
  } else if (b2_per_s2_ == 0.0) {
    c = std::exp(-a * dt_s);
    s = c * dt_s;
  } else {
    const double beta = std::sqrt(-b2_per_s2_);
    if (beta * dt_s < 1.0) {  // sinh itself: (slow - fast) / 2 would cancel
      const double decay = std::exp(-a * dt_s);
      c = decay * std::cosh(beta * dt_s);
      s = decay * std::sinh(beta * dt_s) / beta;
    } else {  // the two poles' decays: cosh and sinh alone overflow over a long dt
      // The slow pole a - beta as w^2 / (a + beta): the difference cancels at a large zeta.
      const double slow = std::exp(-we2_ / (a + beta) * dt_s);
      const double fast = std::exp(-(a + beta) * dt_s);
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

std::optional<SpoolValve::ContactBracket> SpoolValve::FirstContact(const StateVector& x,
                                                                   double command_v,
                                                                   double horizon_s) const {
  assert(std::isfinite(half_damped_period_s_));
  const auto clearance_at = [&](double t_s) {
    StateVector q = x;
    Advance(q, command_v, kSpoolFree, t_s);
    return Clearance(q);
  };
  // x_v' = e^{-a t} (v cos(b t) - (w^2 e + a v) / b sin(b t)) turns at b t = atan2(v b, w^2 e +
  // a v) + n pi. Once the envelope e^{-a t} sqrt(e^2 + ((v + a e) / b)^2) about the target lies
  // inside the stops, no later turning point reaches them.
  const int i = index_;
  const double a = decay_per_s_, b = std::sqrt(b2_per_s2_);
  const double target_m = gain_m_per_v_ * SaturateCommand(command_v);
  const double e = x[i] - target_m, v = x[i + 1];
  const double amplitude_m = RingingAmplitude_m(x, command_v);
  const double room_m = d_.max_spool_position_m - std::abs(target_m);
  double phase_rad = std::atan2(v * b, we2_ * e + a * v);
  if (phase_rad <= 0.0) phase_rad += M_PI;
  // The bracket's start must be clear of the stops: a spool just released from one starts on it,
  // and half-way to its first turning point it is off it.
  double from_s = clearance_at(0.0) > 0.0 ? 0.0 : 0.5 * phase_rad / b;
  if (from_s >= horizon_s || clearance_at(from_s) <= 0.0) return std::nullopt;
  for (double t_s = phase_rad / b;; t_s += half_damped_period_s_) {
    if (room_m > 0.0 && amplitude_m * std::exp(-a * t_s) < room_m) return std::nullopt;
    const double to_s = std::min(t_s, horizon_s);
    if (clearance_at(to_s) <= 0.0) return ContactBracket{from_s, to_s};
    if (t_s >= horizon_s) return std::nullopt;
    from_s = t_s;
  }
}

double SpoolValve::RingingAmplitude_m(const StateVector& x, double command_v) const {
  const int i = index_;
  const double e = x[i] - gain_m_per_v_ * SaturateCommand(command_v), v = x[i + 1];
  return std::hypot(e, (v + decay_per_s_ * e) / std::sqrt(b2_per_s2_));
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
