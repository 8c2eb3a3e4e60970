#include "model/two_chamber_parameters.h"

#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

namespace hydroservo {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Gauge pressure of absolute vacuum at standard atmosphere: no fluid pressure lies below it.
constexpr double kVacuumGaugePa = -101325.0;
using P = TwoChamberParameters;

// The size follows the list: no entry left zero-initialized.
const auto kTable = std::to_array<TwoChamberParameterInfo>({
    {"cap_area_m2", "m^2", "cap-side piston area A1", &P::cap_area_m2, 0, true, kInf},
    {"rod_side_area_m2", "m^2", "rod-side annulus area A2", &P::rod_side_area_m2, 0, true, kInf},
    {"half_stroke_m", "m", "half the piston stroke (travel is +-half about mid-stroke)",
     &P::half_stroke_m, 0, true, kInf},
    {"cap_dead_volume_m3", "m^3", "cap chamber's dead and line volume V01", &P::cap_dead_volume_m3,
     0, true, kInf},
    {"rod_dead_volume_m3", "m^3", "rod chamber's dead and line volume V02", &P::rod_dead_volume_m3,
     0, true, kInf},
    {"internal_leakage_m3_per_s_pa", "m^3/(s Pa)", "leakage across the piston C_i",
     &P::internal_leakage_m3_per_s_pa, 0, false, kInf},
    {"external_leakage_m3_per_s_pa", "m^3/(s Pa)", "leakage of each chamber to the outside C_e",
     &P::external_leakage_m3_per_s_pa, 0, false, kInf},
    {"supply_pressure_pa", "Pa", "supply pressure P_s", &P::supply_pressure_pa, 0, true, kInf},
    {"tank_pressure_pa", "Pa", "tank pressure P_t (gauge)", &P::tank_pressure_pa, -kInf, false,
     kInf},
    {"cavitation_pressure_pa", "Pa", "cavitation floor of the chamber pressures (gauge)",
     &P::cavitation_pressure_pa, kVacuumGaugePa, false, kInf},
    {"bulk_modulus_pa", "Pa", "effective bulk modulus beta_e", &P::bulk_modulus_pa, 0, true, kInf},
    {"discharge_coefficient", "1", "orifice discharge coefficient C_d", &P::discharge_coefficient,
     0, true, 1},
    {"area_gradient_m", "m", "area gradient w of each metering edge", &P::area_gradient_m, 0, true,
     kInf},
    {"density_kg_m3", "kg/m^3", "fluid mass density rho", &P::density_kg_m3, 0, true, kInf},
    {"lap_pa_m", "m", "lap of edge P-A (> 0 underlap, < 0 overlap)", &P::lap_pa_m, -kInf, false,
     kInf},
    {"lap_at_m", "m", "lap of edge A-T (> 0 underlap, < 0 overlap)", &P::lap_at_m, -kInf, false,
     kInf},
    {"lap_pb_m", "m", "lap of edge P-B (> 0 underlap, < 0 overlap)", &P::lap_pb_m, -kInf, false,
     kInf},
    {"lap_bt_m", "m", "lap of edge B-T (> 0 underlap, < 0 overlap)", &P::lap_bt_m, -kInf, false,
     kInf},
    {"mass_kg", "kg", "mass of piston, rod and load m", &P::mass_kg, 0, true, kInf},
    {"max_spool_position_m", "m", "spool stop x_v,max", &P::max_spool_position_m, 0, true, kInf},
    {"valve_natural_frequency_rad_s", "rad/s", "spool natural frequency w_e",
     &P::valve_natural_frequency_rad_s, 0, true, kMaxValveFrequencyRadS},
    {"valve_damping_ratio", "1", "spool damping ratio zeta", &P::valve_damping_ratio, 0, true,
     kMaxValveDampingRatio},
    {"max_command_v", "V", "command that drives the spool to x_v,max", &P::max_command_v, 0, true,
     kInf},
    {"transition_pressure_pa", "Pa", "laminar transition pressure p_cr of each edge",
     &P::transition_pressure_pa, 0, true, kInf},
    {"coulomb_friction_n", "N", "Coulomb friction F_c", &P::coulomb_friction_n, 0, false, kInf},
    {"viscous_friction_n_s_per_m", "N s/m", "viscous friction b", &P::viscous_friction_n_s_per_m, 0,
     false, kInf},
    {"stribeck_excess_friction_n", "N", "breakaway friction above Coulomb F_s - F_c",
     &P::stribeck_excess_friction_n, 0, false, kInf},
    {"stribeck_velocity_m_s", "m/s", "Stribeck velocity v_st", &P::stribeck_velocity_m_s, 0, true,
     kInf},
    {"friction_velocity_scale_m_s", "m/s", "velocity scale v_s of tanh(v/v_s) Coulomb smoothing",
     &P::friction_velocity_scale_m_s, 0, true, kInf},
    {"seal_friction_n_per_pa", "N/Pa", "growth of the Coulomb level with the chamber pressures",
     &P::seal_friction_n_per_pa, 0, false, kInf},
    {"spring_stiffness_n_per_m", "N/m", "environmental stiffness k", &P::spring_stiffness_n_per_m,
     0, false, kInf},
    {"end_stop_stiffness_n_per_m", "N/m", "stiffness of the piston end stops",
     &P::end_stop_stiffness_n_per_m, 0, true, kInf},
    {"end_stop_damping_n_s_per_m2", "N s/m^2", "end-stop damping per metre of penetration",
     &P::end_stop_damping_n_s_per_m2, 0, false, kInf},
});

void CheckLap(const P& p, double P::*lap, std::string_view key, const std::string& prefix) {
  const double u = p.*lap;
  if (!(std::abs(u) < p.max_spool_position_m)) {
    throw std::invalid_argument(fmt::format(
        "{}parameter {} = {:g} m violates the rule |{}| < max_spool_position_m = {:g} m (an "
        "overlap at least the spool's travel never opens, an underlap that long never closes)",
        prefix, key, u, key, p.max_spool_position_m));
  }
}

}  // namespace

std::span<const TwoChamberParameterInfo> TwoChamberParameterTable() { return kTable; }

const TwoChamberParameterInfo* FindTwoChamberParameter(std::string_view key) {
  for (const auto& info : kTable)
    if (info.key == key) return &info;
  return nullptr;
}

void Validate(const TwoChamberParameters& p, const std::string& where) {
  const std::string prefix = where.empty() ? "" : where + ": ";
  CheckParameterRules(TwoChamberParameterTable(), p, prefix);
  if (p.rod_side_area_m2 > p.cap_area_m2) {
    throw std::invalid_argument(
        fmt::format("{}parameter rod_side_area_m2 = {:g} m^2 violates the rule rod_side_area_m2 <= "
                    "cap_area_m2 = {:g} m^2 (the rod side is the cap area less the rod's)",
                    prefix, p.rod_side_area_m2, p.cap_area_m2));
  }
  CheckLap(p, &P::lap_pa_m, "lap_pa_m", prefix);
  CheckLap(p, &P::lap_at_m, "lap_at_m", prefix);
  CheckLap(p, &P::lap_pb_m, "lap_pb_m", prefix);
  CheckLap(p, &P::lap_bt_m, "lap_bt_m", prefix);
  if (!(p.tank_pressure_pa < p.supply_pressure_pa)) {
    throw std::invalid_argument(
        fmt::format("{}parameter tank_pressure_pa = {:g} Pa violates the rule tank_pressure_pa < "
                    "supply_pressure_pa = {:g} Pa",
                    prefix, p.tank_pressure_pa, p.supply_pressure_pa));
  }
  if (!(p.cavitation_pressure_pa < p.tank_pressure_pa)) {
    throw std::invalid_argument(fmt::format(
        "{}parameter cavitation_pressure_pa = {:g} Pa violates the rule cavitation_pressure_pa < "
        "tank_pressure_pa = {:g} Pa (a tank below the floor would cavitate at rest)",
        prefix, p.cavitation_pressure_pa, p.tank_pressure_pa));
  }
}

TwoChamberParameters SymmetricTwoChamber(const PlantParameters& pp) {
  TwoChamberParameters t;
  t.cap_area_m2 = pp.piston_area_m2;
  t.rod_side_area_m2 = pp.piston_area_m2;
  t.half_stroke_m = pp.half_stroke_m;
  t.cap_dead_volume_m3 = pp.total_volume_m3 / 2 - pp.piston_area_m2 * pp.half_stroke_m;
  if (!(t.cap_dead_volume_m3 > 0.0))
    throw std::invalid_argument(fmt::format(
        "the paper's plant with half_stroke_m = {:g} m has no two-chamber equivalent: its "
        "stroke must be shorter than total_volume_m3 / piston_area_m2 = {:g} m",
        pp.half_stroke_m, pp.total_volume_m3 / pp.piston_area_m2));
  t.rod_dead_volume_m3 = t.cap_dead_volume_m3;
  t.internal_leakage_m3_per_s_pa = pp.leakage_m3_per_s_pa;
  t.external_leakage_m3_per_s_pa = 0.0;
  t.supply_pressure_pa = pp.supply_pressure_pa;
  t.tank_pressure_pa = 0.0;
  t.bulk_modulus_pa = pp.bulk_modulus_pa;
  t.discharge_coefficient = pp.discharge_coefficient;
  t.area_gradient_m = pp.area_gradient_m;
  t.density_kg_m3 = pp.density_kg_m3;
  t.lap_pa_m = t.lap_at_m = t.lap_pb_m = t.lap_bt_m = 0.0;
  t.mass_kg = pp.mass_kg;
  t.max_spool_position_m = pp.max_spool_position_m;
  t.valve_natural_frequency_rad_s = pp.valve_natural_frequency_rad_s;
  t.valve_damping_ratio = pp.valve_damping_ratio;
  t.max_command_v = pp.max_command_v;
  t.transition_pressure_pa = pp.transition_pressure_pa / 2;
  t.coulomb_friction_n = pp.coulomb_friction_n;
  t.viscous_friction_n_s_per_m = pp.viscous_friction_n_s_per_m;
  t.stribeck_excess_friction_n = pp.stribeck_excess_friction_n;
  t.stribeck_velocity_m_s = pp.stribeck_velocity_m_s;
  t.friction_velocity_scale_m_s = pp.friction_velocity_scale_m_s;
  t.seal_friction_n_per_pa = 0.0;
  t.spring_stiffness_n_per_m = pp.spring_stiffness_n_per_m;
  t.end_stop_stiffness_n_per_m = pp.end_stop_stiffness_n_per_m;
  t.end_stop_damping_n_s_per_m2 = pp.end_stop_damping_n_s_per_m2;
  return t;
}

}  // namespace hydroservo
