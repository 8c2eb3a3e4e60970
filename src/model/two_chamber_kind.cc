#include "model/two_chamber_kind.h"

#include "model/orifice.h"
#include "model/two_chamber_derived.h"
#include "model/two_chamber_plant.h"

namespace hydroservo {

std::vector<CatalogKey> TwoChamberKind::CatalogKeys() {
  using C = CatalogInputs;
  std::vector<CatalogKey> keys(ValveCatalogKeys().begin(), ValveCatalogKeys().end());
  keys.insert(keys.end(), {{"bore_m", "m", "piston diameter D", &C::bore_m, "cap_area_m2", ""},
                           {"rod_diameter_m", "m", "rod diameter d", &C::rod_diameter_m,
                            "rod_side_area_m2", ""},
                           {"stroke_m", "m", "stroke L", &C::stroke_m, "half_stroke_m", ""}});
  return keys;
}

void TwoChamberKind::ApplyCatalog(const CatalogInputs& c, TwoChamberParameters& p) {
  if (c.rated_flow_m3_per_s) {
    const double drop_pa = c.rated_pressure_drop_pa.value_or(kDefaultRatedPressureDropPa);
    p.area_gradient_m = AreaGradientForRatedFlow(
        *c.rated_flow_m3_per_s, p.discharge_coefficient, p.density_kg_m3, p.max_spool_position_m,
        RegularizedRoot(drop_pa / 2, p.transition_pressure_pa * p.transition_pressure_pa));
  }
  if (c.valve_bandwidth_hz)
    p.valve_natural_frequency_rad_s = NaturalFrequencyForBandwidth(*c.valve_bandwidth_hz);
  if (c.bore_m) p.cap_area_m2 = CircleAreaM2(*c.bore_m);
  if (c.rod_diameter_m) p.rod_side_area_m2 = p.cap_area_m2 - CircleAreaM2(*c.rod_diameter_m);
  if (c.stroke_m) p.half_stroke_m = *c.stroke_m / 2;
}

std::unique_ptr<Plant> TwoChamberKind::Make(const TwoChamberOptions& o) {
  return std::make_unique<TwoChamberPlant>(o.parameters, o.external_force);
}

std::vector<DerivedSection> TwoChamberKind::Derived(const TwoChamberOptions& o,
                                                    const ValveOperatingPoint&) {
  const TwoChamberParameters& p = o.parameters;
  hydroservo::Validate(p);
  const TwoChamberDerived d = DeriveTwoChamber(p);
  const BlockedChambers extend = SolveBlockedChambers(p, p.max_spool_position_m);
  const BlockedChambers retract = SolveBlockedChambers(p, -p.max_spool_position_m);
  DerivedSection s{"derived quantities", {}, {}};
  s.rows = {
      {"hydraulic_natural_frequency_mid_stroke_rad_s", d.mid_stroke_frequency_rad_s, "rad/s",
       "sqrt((beta_e/m)(A1^2/V1 + A2^2/V2)) at x = 0"},
      {"hydraulic_natural_frequency_min_rad_s", d.min_frequency_rad_s, "rad/s",
       "its minimum over the stroke"},
      {"hydraulic_natural_frequency_min_at_m", d.min_frequency_position_m, "m", "where it is"},
      {"extend_speed_m_s", d.extend_speed_m_s, "m/s",
       "no load, spool at its stop (regularization, leakage, friction neglected)"},
      {"retract_speed_m_s", d.retract_speed_m_s, "m/s", "the same, retracting"},
      {"extend_stall_force_n", d.extend_stall_force_n, "N", "A1 P_s - A2 P_t, without leakage"},
      {"retract_stall_force_n", d.retract_stall_force_n, "N", "A2 P_s - A1 P_t, without leakage"},
      {"blocked_extend_cap_pressure_pa", extend.cap_pressure_pa, "Pa",
       "piston blocked, spool at +x_v,max: what the leakage lets the cap chamber reach"},
      {"blocked_extend_rod_pressure_pa", extend.rod_pressure_pa, "Pa", "and the rod chamber"},
      {"blocked_extend_force_n", extend.piston_force_n, "N", "A1 P1 - A2 P2 there"},
      {"blocked_retract_force_n", retract.piston_force_n, "N",
       "the same with the spool at -x_v,max (negative: pulling)"},
      {"null_leakage_m3_s", NullLeakageFlow(p), "m^3/s",
       "supply flow of the centred spool against a blocked piston"},
  };
  return {std::move(s)};
}

std::pair<double, double> TwoChamberKind::FullOpeningSpeeds(const TwoChamberOptions& o) {
  const TwoChamberDerived d = DeriveTwoChamber(o.parameters);
  return {d.extend_speed_m_s, d.retract_speed_m_s};
}

}  // namespace hydroservo
