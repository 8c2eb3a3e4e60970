#include "model/parameters.h"

#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

namespace hydroservo {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
using P = PlantParameters;

// Positive, non-negative and bounded parameters, in the order `params` prints them.
const std::array<ParameterInfo, 23> kTable{{
    {"supply_pressure_pa", "Pa", "supply pressure P_s", &P::supply_pressure_pa, 0, true, kInf},
    {"total_volume_m3", "m^3", "total actuator volume V_t", &P::total_volume_m3, 0, true, kInf},
    {"bulk_modulus_pa", "Pa", "effective bulk modulus beta_e", &P::bulk_modulus_pa, 0, true, kInf},
    {"piston_area_m2", "m^2", "actuator ram area A", &P::piston_area_m2, 0, true, kInf},
    {"leakage_m3_per_s_pa", "m^3/(s Pa)", "total leakage coefficient C_tm", &P::leakage_m3_per_s_pa,
     0, false, kInf},
    {"discharge_coefficient", "1", "orifice discharge coefficient C_d", &P::discharge_coefficient,
     0, true, 1},
    {"area_gradient_m", "m", "spool valve area gradient w", &P::area_gradient_m, 0, true, kInf},
    {"density_kg_m3", "kg/m^3", "fluid mass density rho", &P::density_kg_m3, 0, true, kInf},
    {"mass_kg", "kg", "mass of piston and load m", &P::mass_kg, 0, true, kInf},
    {"max_spool_position_m", "m", "spool stop x_v,max", &P::max_spool_position_m, 0, true, kInf},
    {"valve_natural_frequency_rad_s", "rad/s", "spool natural frequency w_e",
     &P::valve_natural_frequency_rad_s, 0, true, kMaxValveFrequencyRadS},
    {"valve_damping_ratio", "1", "spool damping ratio zeta", &P::valve_damping_ratio, 0, true,
     kMaxValveDampingRatio},
    {"max_command_v", "V", "command that drives the spool to x_v,max", &P::max_command_v, 0, true,
     kInf},
    {"transition_pressure_pa", "Pa", "laminar transition pressure p_cr of the orifice",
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
    {"spring_stiffness_n_per_m", "N/m", "environmental stiffness k", &P::spring_stiffness_n_per_m,
     0, false, kInf},
    {"half_stroke_m", "m", "half the piston stroke (travel is +-half about mid-stroke)",
     &P::half_stroke_m, 0, true, kInf},
    {"end_stop_stiffness_n_per_m", "N/m", "stiffness of the piston end stops",
     &P::end_stop_stiffness_n_per_m, 0, true, kInf},
    {"end_stop_damping_n_s_per_m2", "N s/m^2", "end-stop damping per metre of penetration",
     &P::end_stop_damping_n_s_per_m2, 0, false, kInf},
}};

}  // namespace

std::string ParameterRule(double min_value, bool min_exclusive, double max_value) {
  const char* open = min_exclusive ? ">" : ">=";
  if (std::isinf(min_value) && std::isinf(max_value)) return "finite";
  if (std::isinf(min_value)) return fmt::format("<= {:g}", max_value);
  if (std::isinf(max_value)) return fmt::format("{} {:g}", open, min_value);
  return fmt::format("in {}{:g}, {:g}]", min_exclusive ? "(" : "[", min_value, max_value);
}

bool ParameterAdmits(double value, double min_value, bool min_exclusive, double max_value) {
  const bool below = min_exclusive ? !(value > min_value) : !(value >= min_value);
  return std::isfinite(value) && !below && !(value > max_value);
}

void ThrowParameterViolation(const std::string& prefix, std::string_view key, double value,
                             std::string_view unit, const std::string& rule,
                             std::string_view description) {
  // A ratio's unit "1" reads as a second number ("= -1 1 violates"): it is left out.
  throw std::invalid_argument(fmt::format("{}parameter {} = {:g}{}{} violates the rule {} ({})",
                                          prefix, key, value, unit == "1" ? "" : " ",
                                          unit == "1" ? "" : unit, rule, description));
}

std::span<const ParameterInfo> ParameterTable() { return kTable; }

const ParameterInfo* FindParameter(std::string_view key) {
  for (const auto& info : kTable)
    if (info.key == key) return &info;
  return nullptr;
}

std::vector<std::string> ParameterSetNames() { return {"paper-5.2", "paper-table1"}; }

PlantParameters ParameterSet(std::string_view name) {
  // "paper-5.2": the values listed in section 5.2, whose derived constants match the printed gamma.
  PlantParameters p;
  if (name == "paper-5.2") return p;
  // "paper-table1": Table 1 differs in bulk modulus, leakage and friction.
  if (name == "paper-table1") {
    p.bulk_modulus_pa = 7.6e8;
    p.leakage_m3_per_s_pa = 5e-13;
    p.coulomb_friction_n = 0.3063;
    return p;
  }
  throw std::invalid_argument(
      fmt::format("unknown parameter set \"{}\"; allowed: paper-5.2, paper-table1", name));
}

void Validate(const PlantParameters& p, const std::string& where) {
  CheckParameterRules(ParameterTable(), p, where.empty() ? "" : where + ": ");
}

}  // namespace hydroservo
