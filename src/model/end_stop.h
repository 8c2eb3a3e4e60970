#pragma once
// The piston's end stops, shared by the plants: a stiff Hunt-Crossley contact.

#include <cmath>

namespace hydroservo {

struct EndStopLaw {
  double half_stroke_m;  ///< the piston travels in [-half, +half] about mid-stroke
  double stiffness_n_per_m;
  double damping_n_s_per_m2;  ///< lambda: damping per metre of penetration
};

/// Force (N) of the stops beyond +-half_stroke_m: F = delta (k + lambda v_in) for penetration
/// delta, so the force is continuous at contact and never pulls the piston into the stop.
/// Scalar-templated for automatic differentiation.
template <class T>
T EndStopForce(const EndStopLaw& s, const T& position_m, const T& velocity_m_s) {
  using std::abs;
  const T over_m = abs(position_m) - s.half_stroke_m;
  if (over_m <= 0.0) return T(0.0);
  const double outward = position_m > 0.0 ? 1.0 : -1.0;
  // Damping proportional to penetration (Hunt-Crossley form) keeps the force continuous at contact.
  T push_n = over_m * (s.stiffness_n_per_m + s.damping_n_s_per_m2 * outward * velocity_m_s);
  if (push_n < 0.0) push_n = T(0.0);
  return -outward * push_n;
}

/// The contact's regime, continuous across its kinks: the push over the stiffness (m) while the
/// stop pushes, the non-positive gap or pull otherwise. Its sign changes where the force's
/// Jacobian jumps: at touch-down, and where the damping term ends the push.
inline double EndStopContact(const EndStopLaw& s, double position_m, double velocity_m_s) {
  const double over_m = std::abs(position_m) - s.half_stroke_m;
  if (over_m <= 0.0) return over_m;
  const double outward = position_m > 0.0 ? 1.0 : -1.0;
  return over_m * (s.stiffness_n_per_m + s.damping_n_s_per_m2 * outward * velocity_m_s) /
         s.stiffness_n_per_m;
}

}  // namespace hydroservo
