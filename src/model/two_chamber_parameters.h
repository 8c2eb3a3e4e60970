#pragma once
// Physical parameters of the two-chamber single-rod cylinder plant (DESIGN.md section 2b), SI
// units, gauge pressures.

#include <span>
#include <string>
#include <string_view>

#include "model/parameters.h"

namespace hydroservo {

/// Every physical parameter of the two-chamber plant. Keys shared with the paper's plant are
/// spelled as in PlantParameters. Defaults: a small press (issue 9 section 3): 40 mm bore, 25 mm
/// rod, 200 mm stroke, 10 MPa supply, a critical-centre valve whose full opening extends the
/// unloaded piston at about 0.2 m/s, 20 kg moving mass, mineral oil's bulk modulus and a short hose
/// per chamber.
struct TwoChamberParameters {
  double cap_area_m2 = 1.2566370614359172e-3;     ///< A1 = pi (40 mm)^2 / 4
  double rod_side_area_m2 = 7.65763209312512e-4;  ///< A2 = A1 - pi (25 mm)^2 / 4, the annulus
  double half_stroke_m = 0.1;                     ///< L/2; x in [-L/2, L/2] about mid-stroke
  double cap_dead_volume_m3 = 5e-5;               ///< V01: port, manifold and ~0.5 m of 10 mm hose
  double rod_dead_volume_m3 = 5e-5;               ///< V02
  /// C_i, across the piston seal: 60 mL/min at 10 MPa, a worn-in seal of this size.
  double internal_leakage_m3_per_s_pa = 1e-13;
  double external_leakage_m3_per_s_pa = 0.0;  ///< C_e, from each chamber to the outside
  double supply_pressure_pa = 10e6;           ///< P_s
  double tank_pressure_pa = 0.0;              ///< P_t
  double cavitation_pressure_pa = -1e5;  ///< the floor no chamber pressure falls below (~vacuum)
  double bulk_modulus_pa = 1.4e9;        ///< beta_e, mineral oil without entrained air
  double discharge_coefficient = 0.61;   ///< C_d of each metering edge
  double area_gradient_m = 6.0e-3;       ///< w of each metering edge
  double density_kg_m3 = 870.0;          ///< rho
  double lap_pa_m = 0.0;                 ///< u_PA: > 0 underlap, < 0 overlap, 0 critical centre
  double lap_at_m = 0.0;                 ///< u_AT
  double lap_pb_m = 0.0;                 ///< u_PB
  double lap_bt_m = 0.0;                 ///< u_BT
  double mass_kg = 20.0;                 ///< m, piston, rod and tool
  double max_spool_position_m = 5e-4;    ///< x_v,max, spool stop
  double valve_natural_frequency_rad_s = 102.76;  ///< w_e, as the paper's valve
  double valve_damping_ratio = 0.7;               ///< zeta
  double max_command_v = 10.0;                    ///< command that opens the spool to x_v,max
  double transition_pressure_pa = 1e5;            ///< p_cr of each edge's regularized root
  /// F_c, seal preload: 0.4 % of the stall force. With v_s = 1 mm/s its slope at rest,
  /// F_c / (v_s m) = 2500 1/s, limits an explicit solver's steps while the piston is near rest.
  double coulomb_friction_n = 50.0;
  double viscous_friction_n_s_per_m = 100.0;  ///< b
  double stribeck_excess_friction_n = 0.0;    ///< F_s - F_c, breakaway above Coulomb
  double stribeck_velocity_m_s = 0.01;        ///< v_st
  double friction_velocity_scale_m_s = 1e-3;  ///< v_s in tanh(v / v_s), smooths Coulomb
  /// f_p: the seals' Coulomb level grows by f_p (max(P1, 0) + max(P2, 0)), as Simscape's
  /// Cylinder Friction F_C = F_pr + f_cfr (p_A + p_B); 0 switches it off.
  double seal_friction_n_per_pa = 0.0;
  double spring_stiffness_n_per_m = 0.0;     ///< k, environmental stiffness
  double end_stop_stiffness_n_per_m = 1e8;   ///< spring of the piston end stops
  double end_stop_damping_n_s_per_m2 = 7e8;  ///< lambda: damping per metre of penetration
                                             ///< (critical at the stall force's penetration)

  /// Spool position per volt of command, k_u = x_v,max / max_command_v.
  double spool_gain_m_per_v() const { return max_spool_position_m / max_command_v; }
};

using TwoChamberParameterInfo = BasicParameterInfo<TwoChamberParameters>;

/// The table of every two-chamber parameter, in a fixed order.
std::span<const TwoChamberParameterInfo> TwoChamberParameterTable();

/// Finds a two-chamber parameter by key; nullptr when there is none.
const TwoChamberParameterInfo* FindTwoChamberParameter(std::string_view key);

/// Checks every parameter against its rule, then the cross rules: rod_side_area_m2 <= cap_area_m2,
/// |lap| < max_spool_position_m for each edge (an overlap as long as the spool's travel would
/// never open), cavitation_pressure_pa < tank_pressure_pa < supply_pressure_pa.
/// @throws std::invalid_argument naming the key(s), value(s) and the rule on the first violation;
///         `where` is prefixed to the message (a file and line, or empty).
void Validate(const TwoChamberParameters& p, const std::string& where = "");

/// The paper's symmetric plant as a two-chamber plant (DESIGN.md 2b): A1 = A2 = A, V01 = V02 =
/// V_t/2 - A L/2 (both chambers V_t/2 at mid-stroke), critical centre, P_t = 0, C_e = 0, C_i =
/// C_tm. Per edge C_d w sqrt(2/rho) r(dp/2; p_cr/2) equals the paper's C_0 r(dp; p_cr) with
/// P1 = (P_s + P_L)/2, so C_d and w carry over and each edge's p_cr is half the paper's.
/// @throws std::invalid_argument when the stroke does not fit the volume (L >= V_t / A).
TwoChamberParameters SymmetricTwoChamber(const PlantParameters& paper);

}  // namespace hydroservo
