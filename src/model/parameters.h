#pragma once
// Physical parameters of the valve-cylinder-load plant (DESIGN.md section 2), SI units throughout.

#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace hydroservo {

/// Every physical parameter of the 5-state model. Names carry their units.
struct PlantParameters {
  double supply_pressure_pa = 5e6;                ///< P_s
  double total_volume_m3 = 2.44e-5;               ///< V_t, both chambers and lines
  double bulk_modulus_pa = 3.6e8;                 ///< beta_e, effective
  double piston_area_m2 = 2.4e-4;                 ///< A
  double leakage_m3_per_s_pa = 7.52e-12;          ///< C_tm, total leakage coefficient
  double discharge_coefficient = 0.61;            ///< C_d
  double area_gradient_m = 2.39e-3;               ///< w, spool area gradient
  double density_kg_m3 = 870.0;                   ///< rho
  double mass_kg = 9.19;                          ///< m, piston and load
  double max_spool_position_m = 2.38e-4;          ///< x_v,max, spool stop
  double valve_natural_frequency_rad_s = 102.76;  ///< w_e = sqrt(10560), eq. 11
  double valve_damping_ratio = 0.7;               ///< zeta
  double max_command_v = 10.0;                    ///< command that opens the spool to x_v,max
  double transition_pressure_pa = 1e5;            ///< p_cr of the regularized orifice root
  double coulomb_friction_n = 0.247;              ///< F_c
  double viscous_friction_n_s_per_m = 0.0;        ///< b
  double stribeck_excess_friction_n = 0.0;        ///< F_s - F_c, breakaway above Coulomb
  double stribeck_velocity_m_s = 0.01;            ///< v_st
  double friction_velocity_scale_m_s = 1e-3;      ///< v_s in tanh(v / v_s), smooths Coulomb
  double spring_stiffness_n_per_m = 0.0;          ///< k, environmental stiffness
  double half_stroke_m = 0.1;                ///< piston travels in [-half, +half] about mid-stroke
  double end_stop_stiffness_n_per_m = 1e8;   ///< spring of the piston end stops
  double end_stop_damping_n_s_per_m2 = 5e9;  ///< lambda: damping per metre of penetration
                                             ///< (critical at the stall force's penetration)

  /// Spool position per volt of command, k_u = x_v,max / max_command_v.
  double spool_gain_m_per_v() const { return max_spool_position_m / max_command_v; }
};

/// The text of a bound: "> 0", ">= 0", "<= 1", "in (0, 1]", or "finite" when there is none.
std::string ParameterRule(double min_value, bool min_exclusive, double max_value);

/// The spool's bounds, shared by the plants' tables: far past any servo valve (about 1e4 rad/s,
/// zeta near 0.7), they keep its response time 1 / w_e a step the clock can take at t = 1e3 s
/// and its exponentials finite (w_e = 1e20 stalled at t = 1 ms, zeta = 1e300 at t = 0).
inline constexpr double kMaxValveFrequencyRadS = 1e8;
inline constexpr double kMaxValveDampingRatio = 1e6;

/// Whether a value is finite and within its bounds.
bool ParameterAdmits(double value, double min_value, bool min_exclusive, double max_value);

/// How a parameter of the struct P may be set: name, unit, description and the rule its value
/// must obey. One template for every plant's parameter table.
template <class P>
struct BasicParameterInfo {
  std::string_view key;
  std::string_view unit;
  std::string_view description;
  double P::*member;
  double min_value;    ///< lower bound, -infinity when none
  bool min_exclusive;  ///< true: value must be strictly above min_value
  double max_value;    ///< upper bound (inclusive), infinity when none

  std::string Rule() const { return ParameterRule(min_value, min_exclusive, max_value); }
  bool Admits(double value) const {
    return ParameterAdmits(value, min_value, min_exclusive, max_value);
  }
};

using ParameterInfo = BasicParameterInfo<PlantParameters>;

/// @throws std::invalid_argument "PREFIXparameter KEY = VALUE UNIT violates the rule RULE
///         (DESCRIPTION)".
[[noreturn]] void ThrowParameterViolation(const std::string& prefix, std::string_view key,
                                          double value, std::string_view unit,
                                          const std::string& rule, std::string_view description);

/// Checks each parameter of `table` in `p` against its rule, in the table's order.
/// @throws std::invalid_argument (ThrowParameterViolation's message) on the first violation.
template <class P>
void CheckParameterRules(std::span<const BasicParameterInfo<P>> table, const P& p,
                         const std::string& prefix) {
  for (const auto& info : table) {
    const double v = p.*info.member;
    if (!info.Admits(v))
      ThrowParameterViolation(prefix, info.key, v, info.unit, info.Rule(), info.description);
  }
}

/// The table of every parameter, in a fixed order.
std::span<const ParameterInfo> ParameterTable();

/// Finds a parameter by key; nullptr when there is none.
const ParameterInfo* FindParameter(std::string_view key);

/// Names of the built-in parameter sets; the first is the default.
std::vector<std::string> ParameterSetNames();

/// The built-in set of that name.
/// @throws std::invalid_argument naming the allowed sets when there is no such set.
PlantParameters ParameterSet(std::string_view name);

/// Checks every parameter against its rule and the cross-parameter rules.
/// @throws std::invalid_argument "parameter KEY = VALUE violates RULE (description)" on the first
///         violation; `where` is prefixed to the message (a file and line, or empty).
void Validate(const PlantParameters& p, const std::string& where = "");

}  // namespace hydroservo
