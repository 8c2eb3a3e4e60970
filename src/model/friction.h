#pragma once
// Piston friction shared by the plants: Coulomb and Stribeck terms smoothed by tanh, plus viscous.

#include <cmath>

namespace hydroservo {

struct FrictionLaw {
  double coulomb_n;
  double viscous_n_s_per_m;
  double stribeck_excess_n;  ///< F_s - F_c, breakaway above Coulomb
  double stribeck_velocity_m_s;
  double velocity_scale_m_s;  ///< v_s in tanh(v / v_s), which smooths the Coulomb step
};

/// F_f(v) (N) = (F_c + (F_s - F_c) e^{-(v/v_st)^2}) tanh(v / v_s) + b v. Scalar-templated for
/// automatic differentiation.
template <class T>
T FrictionForce(const FrictionLaw& f, const T& velocity_m_s) {
  using std::abs;
  using std::exp;
  // tanh(r) = (1 - e^-2|r|) / (1 + e^-2|r|) with the sign of r: one exp, cheaper than tanh's
  // expm1, and exact to rounding for the velocities that matter to friction.
  // Beyond |r| = 19, tanh(r) rounds to +-1.
  const T r = velocity_m_s / f.velocity_scale_m_s;
  const double sign = r < 0.0 ? -1.0 : 1.0;
  T direction = T(sign);
  if (abs(r) < 19.0) {
    const T e = exp(-2.0 * abs(r));
    direction = sign * ((1.0 - e) / (1.0 + e));
  }
  T level = T(f.coulomb_n);
  if (f.stribeck_excess_n > 0.0) {
    const T rs = velocity_m_s / f.stribeck_velocity_m_s;
    level = level + f.stribeck_excess_n * exp(-rs * rs);
  }
  return level * direction + f.viscous_n_s_per_m * velocity_m_s;
}

/// The slope (N s/m) the tanh smoothing alone gives F_f at v: (F_c + (F_s - F_c)
/// e^{-(v/v_st)^2}) sech^2(v / v_s) / v_s. A numerical device, not damping: a linearization for
/// design leaves it out (at rest it is F_c / v_s, 50,000 N s/m for 50 N over 1 mm/s).
inline double SmoothingSlope(const FrictionLaw& f, double velocity_m_s) {
  const double th = std::tanh(velocity_m_s / f.velocity_scale_m_s);
  const double rs = velocity_m_s / f.stribeck_velocity_m_s;
  const double level = f.coulomb_n + f.stribeck_excess_n * std::exp(-rs * rs);
  return level * (1.0 - th * th) / f.velocity_scale_m_s;
}

}  // namespace hydroservo
