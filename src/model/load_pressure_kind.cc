#include "model/load_pressure_kind.h"

#include <cmath>

#include <fmt/format.h>

#include "model/derived.h"
#include "model/load_pressure_plant.h"
#include "model/orifice.h"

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

std::vector<CatalogKey> LoadPressureKind::CatalogKeys() {
  using C = CatalogInputs;
  std::vector<CatalogKey> keys(ValveCatalogKeys().begin(), ValveCatalogKeys().end());
  keys.insert(keys.end(), {{"bore_m", "m", "piston diameter D", &C::bore_m, "piston_area_m2", ""},
                           {"rod_diameter_m", "m", "diameter d of each rod", &C::rod_diameter_m,
                            "piston_area_m2", "bore_m"},
                           {"stroke_m", "m", "stroke L", &C::stroke_m, "half_stroke_m", ""}});
  return keys;
}

void LoadPressureKind::ApplyCatalog(const CatalogInputs& c, PlantParameters& p) {
  if (c.rated_flow_m3_per_s) {
    // Q = C_d w x_v r(dp) / sqrt(rho) = C_d w x_v sqrt(2/rho) (r(dp) / sqrt(2)).
    const double drop_pa = c.rated_pressure_drop_pa.value_or(kDefaultRatedPressureDropPa);
    p.area_gradient_m = AreaGradientForRatedFlow(
        *c.rated_flow_m3_per_s, p.discharge_coefficient, p.density_kg_m3, p.max_spool_position_m,
        RegularizedRoot(drop_pa, p.transition_pressure_pa * p.transition_pressure_pa) /
            std::sqrt(2.0));
  }
  if (c.valve_bandwidth_hz)
    p.valve_natural_frequency_rad_s = NaturalFrequencyForBandwidth(*c.valve_bandwidth_hz);
  if (c.bore_m)
    p.piston_area_m2 = CircleAreaM2(*c.bore_m) - CircleAreaM2(c.rod_diameter_m.value_or(0.0));
  if (c.stroke_m) p.half_stroke_m = *c.stroke_m / 2;
}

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
