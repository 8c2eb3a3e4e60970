#include "model/load_pressure_kind.h"

#include <fmt/format.h>

#include "model/derived.h"
#include "model/load_pressure_plant.h"

namespace hydroservo {
namespace {

// Whether p is one of the paper's parameter sets, every value as the set has it.
bool IsParameterSet(const PlantParameters& p) {
  for (const std::string& name : ParameterSetNames()) {
    const PlantParameters set = ParameterSet(name);
    bool same = true;
    for (const ParameterInfo& info : ParameterTable())
      same = same && p.*info.member == set.*info.member;
    if (same) return true;
  }
  return false;
}

}  // namespace

std::unique_ptr<Plant> LoadPressureKind::Make(const PlantParameters& o) {
  return std::make_unique<LoadPressurePlant>(o);
}

std::vector<DerivedSection> LoadPressureKind::Derived(const PlantParameters& p,
                                                      const ValveOperatingPoint& at) {
  hydroservo::Validate(p);
  const DerivedQuantities d = Derive(p);
  const BlockedPiston b = SolveBlockedPiston(p);
  const ValveCoefficients v = LinearizeValve(p, at.spool_position_m, at.load_pressure_pa);
  // What the paper printed for its own press only: a user's plant is not the paper's.
  const bool papers = IsParameterSet(p);
  const auto paper_note = [papers](std::string formula, const char* note) {
    return papers ? formula + "; " + note : formula;
  };
  DerivedSection constants{"derived quantities", {}, {}};
  constants.rows = {
      {"c0", d.c0, "m^2/sqrt(kg/m^3)",
       paper_note("C_d w / sqrt(rho)", "paper 5.2 prints 4.9427e-5")},
      {"gamma", d.gamma, "(Pa/s)/(m sqrt(Pa))",
       paper_note("4 beta_e C_0 / V_t", "paper prints 2.917e9")},
      {"alpha", d.alpha, "Pa/m", paper_note("4 beta_e A / V_t", "paper prints 7.2e9, a misprint")},
      {"beta", d.beta, "1/s",
       paper_note("4 beta_e C_tm / V_t", "paper's \"beta = 29.5\" is sqrt(rho), not this")},
      {"max_flow_m3_s", d.max_flow_m3_s, "m^3/s",
       paper_note("C_0 x_v,max sqrt(P_s)", "paper's valve limit 2.5e-5")},
      {"no_load_speed_m_s", d.no_load_speed_m_s, "m/s", "max_flow / A"},
      {"hydraulic_natural_frequency_rad_s", d.hydraulic_natural_frequency_rad_s, "rad/s",
       "sqrt(4 beta_e A^2 / (V_t m))"},
      {"stall_force_n", d.stall_force_n, "N", "P_s A, reached only without leakage"},
      {"blocked_piston_load_pressure_pa", b.load_pressure_pa, "Pa",
       "valve open, piston blocked: C_tm P_L = Q_L(x_v,max, P_L)"},
      {"blocked_piston_force_n", b.force_n, "N", "A P_L there: the force the plant can reach"},
  };
  DerivedSection valve{
      fmt::format("valve coefficients at x_v = {:g} m, P_L = {:g} Pa (eq. 4 linearized)",
                  at.spool_position_m, at.load_pressure_pa),
      {{"spool_position_m", at.spool_position_m, "m", "x_v"},
       {"load_pressure_pa", at.load_pressure_pa, "Pa", "P_L"}},
      {{"flow_gain_m2_s", v.flow_gain_m2_s, "m^2/s", "K_q = dQ_L/dx_v"},
       {"flow_pressure_coefficient_m3_per_s_pa", v.flow_pressure_m3_per_s_pa, "m^3/(s Pa)",
        "K_c = -dQ_L/dP_L"}}};
  return {std::move(constants), std::move(valve)};
}

std::pair<double, double> LoadPressureKind::FullOpeningSpeeds(const PlantParameters& p) {
  const double v = Derive(p).no_load_speed_m_s;
  return {v, v};
}

}  // namespace hydroservo
