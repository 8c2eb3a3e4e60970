#include "model/two_chamber_kind.h"

#include "model/two_chamber_derived.h"
#include "model/two_chamber_plant.h"

namespace hydroservo {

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
