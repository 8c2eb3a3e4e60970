#pragma once
// The servo valve's spool, shared by the plants: second-order dynamics from the command and an
// inelastic stop at +-x_v,max (DESIGN.md section 2), as the plant's witness functions.

#include <algorithm>
#include <optional>
#include <span>

#include "model/plant.h"

namespace hydroservo {

/// The spool's modes: free, or held at one of its stops.
enum SpoolMode : PlantMode { kSpoolFree = 0, kSpoolAtPositiveStop = 1, kSpoolAtNegativeStop = 2 };

struct SpoolDynamics {
  double max_spool_position_m;  ///< x_v,max
  double natural_frequency_rad_s;
  double damping_ratio;
  double max_command_v;  ///< the command that opens the spool to x_v,max
};

/// x_v'' = w_e^2 (k_u sat(u) - x_v) - 2 zeta w_e x_v' while free; x_v' = x_v'' = 0 while held. The
/// stop is inelastic: reaching it moving outward sets x_v = +-x_v,max and x_v' = 0 (witness 0 of
/// the free mode), and the spool leaves the instant its acceleration points inward (witness 0 of a
/// held mode). `position_index` and `position_index + 1` are the spool's states in the plant.
class SpoolValve {
 public:
  SpoolValve(const SpoolDynamics& d, int position_index);

  double SaturateCommand(double command_v) const {
    return std::clamp(command_v, -d_.max_command_v, d_.max_command_v);
  }
  /// The spool position the flow sees: the state, or the stop while held.
  template <class T>
  T Opening(const T& spool_m, PlantMode mode) const {
    if (mode == kSpoolAtPositiveStop) return T(d_.max_spool_position_m);
    if (mode == kSpoolAtNegativeStop) return T(-d_.max_spool_position_m);
    return spool_m;
  }
  /// Writes the spool's two derivatives.
  template <class T>
  void Derivatives(const T* x, const T& command_v, PlantMode mode, T* dxdt) const {
    const int i = index_;
    if (mode == kSpoolFree) {
      T u = command_v;
      if (u > d_.max_command_v) u = T(d_.max_command_v);
      if (u < -d_.max_command_v) u = T(-d_.max_command_v);
      dxdt[i] = x[i + 1];
      dxdt[i + 1] = we2_ * (gain_m_per_v_ * u - x[i]) - two_zeta_we_ * x[i + 1];
    } else {
      dxdt[i] = T(0.0);
      dxdt[i + 1] = T(0.0);
    }
  }
  void ShiftDerivativeForCommand(StateVector& dxdt, double old_v, double new_v,
                                 PlantMode mode) const;

  /// Advances the spool's two states by dt_s >= 0 in closed form under a command held at
  /// command_v: the free mode's linear response (exp(A dt) about the target k_u sat(u)), or no
  /// change while held. The stop is not applied: the plant's witness finds where it is reached.
  void Advance(StateVector& x, double command_v, PlantMode mode, double dt_s) const;
  /// Times (s, from the start) around a spool's first touch of a stop: Clearance is positive at
  /// from_s and non-positive at to_s, with one crossing between.
  struct ContactBracket {
    double from_s;
    double to_s;
  };
  /// Where a free spool starting at x first touches a stop within [0, horizon_s] under a held
  /// command; nullopt when it does not (or no clear start lies within the horizon). Such a spool
  /// can touch a stop and swing back between two instants an integrator looks at, so each of
  /// its turning points (pi / w_d apart) is looked at until its envelope lies inside the stops.
  /// @pre underdamped: half_damped_period_s() is finite.
  std::optional<ContactBracket> FirstContact(const StateVector& x, double command_v,
                                             double horizon_s) const;
  /// The envelope (m) of an underdamped free spool's ringing about its target, sqrt(e^2 +
  /// ((v + a e) / w_d)^2) for e = x_v - k_u sat(u): it decays as e^{-zeta w_e t}.
  /// @pre underdamped.
  double RingingAmplitude_m(const StateVector& x, double command_v) const;
  /// The state index of x_v (x_v' follows it).
  int position_index() const { return index_; }
  /// The time scale (s) of the spool's response to a command step: 1 / w_e, or the fast pole's
  /// 1 / (zeta w_e + w_e sqrt(zeta^2 - 1)) when overdamped. A step much longer than this from a
  /// command change would cross the flow's fast transient with the first stage alone on its old
  /// side, where dopri5's error estimate, whose weights on that stage nearly agree, misses it.
  double response_time_s() const { return response_time_s_; }
  /// Half the damped period pi / w_d (s), infinite unless underdamped: a step no longer than
  /// this holds at most one turning point of the spool.
  double half_damped_period_s() const { return half_damped_period_s_; }

  std::span<const WitnessInfo> witnesses(PlantMode mode) const;
  double WitnessValue(const StateVector& x, double command_v, PlantMode mode) const;
  double WitnessRate(const StateVector& x, PlantMode mode) const;
  PlantMode Reset(StateVector& x, PlantMode mode) const;
  PlantMode InitialMode(StateVector& x) const;

  /// Signed distance (m) of the spool from the nearer stop: positive while free inside the stops.
  double Clearance(const StateVector& x) const;
  /// Non-negative while a held spool is pushed into (or rests on) its stop by the command.
  double HoldMargin(double command_v, PlantMode mode) const;

 private:
  SpoolDynamics d_;
  int index_;
  double we2_;
  double two_zeta_we_;
  double gain_m_per_v_;
  // The closed form's constants: decay a = zeta w_e, b2 = w_e^2 - a^2 (w_d^2 when positive).
  double decay_per_s_;
  double b2_per_s2_;
  double response_time_s_;
  double half_damped_period_s_;
};

}  // namespace hydroservo
