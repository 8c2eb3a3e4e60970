#pragma once
// The external force on the piston of the two-chamber plant (DESIGN.md section 2b): none, a
// constant, a (t_s, force_n) table, or a one-sided workpiece contact. Positive F_ext opposes
// extension: m v' = ... - F_ext.

#include <algorithm>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace hydroservo {

enum class ExternalForceKind { kNone, kConstant, kTable, kWorkpiece };

struct ExternalForce {
  ExternalForceKind kind = ExternalForceKind::kNone;
  double force_n = 0.0;  ///< kConstant: the force
  /// kTable: the force linearly interpolated in time and held beyond the table's ends.
  std::vector<double> times_s;
  std::vector<double> forces_n;
  /// kWorkpiece: F = max(0, k_w d + c_w d v) for penetration d = x - x_w > 0, else 0. Damping
  /// proportional to penetration keeps the force continuous at contact (as the end stops).
  double workpiece_position_m = 0.0;
  double workpiece_stiffness_n_per_m = 5e6;
  double workpiece_damping_n_s_per_m2 = 0.0;

  /// F_ext (N) at time t_s, piston position x (m) and velocity v (m/s). Scalar-templated for
  /// automatic differentiation (time is never differentiated).
  template <class T>
  T Force(double t_s, const T& position_m, const T& velocity_m_s) const {
    switch (kind) {
      case ExternalForceKind::kNone:
        return T(0.0);
      case ExternalForceKind::kConstant:
        return T(force_n);
      case ExternalForceKind::kTable:
        return T(TableForce(t_s));
      case ExternalForceKind::kWorkpiece: {
        const T depth_m = position_m - workpiece_position_m;
        if (depth_m <= 0.0) return T(0.0);
        T push_n =
            depth_m * (workpiece_stiffness_n_per_m + workpiece_damping_n_s_per_m2 * velocity_m_s);
        if (push_n < 0.0) push_n = T(0.0);  // a receding tool is never pulled back
        return push_n;
      }
    }
    return T(0.0);
  }

  /// A workpiece's contact regime, as EndStopContact's: positive while it pushes; 1 for the other
  /// kinds, which have no contact.
  double Contact(double position_m, double velocity_m_s) const {
    if (kind != ExternalForceKind::kWorkpiece) return 1.0;
    const double depth_m = position_m - workpiece_position_m;
    if (depth_m <= 0.0) return depth_m;
    return depth_m * (workpiece_stiffness_n_per_m + workpiece_damping_n_s_per_m2 * velocity_m_s) /
           workpiece_stiffness_n_per_m;
  }

  /// The table's force at t_s: linear between points, the end values beyond them.
  double TableForce(double t_s) const;
};

/// Several forces on the piston, summed (`[[external_force]]`): the tool's weight and a workpiece,
/// a constant process force and a table. One term is the single `[external_force]` table.
struct ExternalForces {
  std::vector<ExternalForce> terms{ExternalForce{}};  ///< at least one

  ExternalForces() = default;
  /// One term: the single table's force, wherever one force is given.
  ExternalForces(ExternalForce one)
      : terms{std::move(one)} {}  // NOLINT(google-explicit-constructor)

  /// The sum of the terms' forces (N), in their order.
  template <class T>
  T Force(double t_s, const T& position_m, const T& velocity_m_s) const {
    T sum = terms.front().Force(t_s, position_m, velocity_m_s);
    for (std::size_t i = 1; i < terms.size(); ++i)
      sum = sum + terms[i].Force(t_s, position_m, velocity_m_s);
    return sum;
  }
  /// Whether a term is a table of time.
  bool time_varying() const;
  /// The first workpiece term, nullptr when there is none.
  const ExternalForce* workpiece() const;
};

/// Key names as a scenario spells them, for the messages.
inline constexpr const char* kExternalForceKey = "force_n";
inline constexpr const char* kExternalTimesKey = "times_s";
inline constexpr const char* kExternalForcesKey = "forces_n";
inline constexpr const char* kWorkpiecePositionKey = "workpiece_position_m";
inline constexpr const char* kWorkpieceStiffnessKey = "workpiece_stiffness_n_per_m";
inline constexpr const char* kWorkpieceDampingKey = "workpiece_damping_n_s_per_m2";

/// Checks the force's data for its kind: a finite constant; a table of at least one point with as
/// many forces as times, finite values and strictly increasing times; a workpiece strictly inside
/// the stroke (-half_stroke_m, half_stroke_m) with stiffness > 0 and damping >= 0.
/// @throws std::invalid_argument naming the key, the value and the rule; `where` is prefixed.
void Validate(const ExternalForce& f, double half_stroke_m, const std::string& where = "");

/// Checks that there is a term, then each as Validate(ExternalForce) does.
/// @throws std::invalid_argument naming the key, the value and the rule; `where` is prefixed.
void Validate(const ExternalForces& f, double half_stroke_m, const std::string& where = "");

}  // namespace hydroservo
