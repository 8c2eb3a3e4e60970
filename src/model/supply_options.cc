#include "model/supply_options.h"

#include <stdexcept>

#include <fmt/format.h>

namespace hydroservo {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
using P = PumpSupplyParameters;

constexpr SupplyParameterInfo kTable[] = {
    {"pump_displacement_m3_per_rev", "m^3/rev", "D, the pump's displacement per revolution",
     &P::pump_displacement_m3_per_rev, 0.0, true, kInf},
    {"pump_speed_rad_s", "rad/s", "n, the pump's shaft speed", &P::pump_speed_rad_s, 0.0, true,
     kInf},
    {"pump_leakage_m3_per_s_pa", "m^3/(s Pa)", "C_lp, the pump's leakage per Pa of p_s - P_t",
     &P::pump_leakage_m3_per_s_pa, 0.0, false, kInf},
    {"relief_cracking_pressure_pa", "Pa", "p_crack, where the relief valve starts to open (gauge)",
     &P::relief_cracking_pressure_pa, -kInf, false, kInf},
    {"relief_override_pa", "Pa", "dp_ov, the rise from cracking to full opening",
     &P::relief_override_pa, 0.0, true, kInf},
    {"relief_full_flow_m3_per_s", "m^3/s", "Q_rv,full, the relief's flow fully open",
     &P::relief_full_flow_m3_per_s, 0.0, true, kInf},
    {"relief_time_constant_s", "s", "tau_rv, the relief's opening lag (0: none)",
     &P::relief_time_constant_s, 0.0, false, kInf},
    {"supply_volume_m3", "m^3", "V_s, the oil between pump and valve (outlet, hose, block)",
     &P::supply_volume_m3, 0.0, true, kInf},
    {"supply_bulk_modulus_pa", "Pa", "beta_s, the supply oil's effective bulk modulus",
     &P::supply_bulk_modulus_pa, 0.0, true, kInf},
    {"supply_leakage_m3_per_s_pa", "m^3/(s Pa)", "C_es, the supply line's leakage to tank",
     &P::supply_leakage_m3_per_s_pa, 0.0, false, kInf},
    {"accumulator_volume_m3", "m^3", "V_T, the gas-charged accumulator's volume (0: none)",
     &P::accumulator_volume_m3, 0.0, false, kInf},
    {"accumulator_precharge_pa", "Pa", "p_0, the accumulator's gas precharge (gauge)",
     &P::accumulator_precharge_pa, 0.0, true, kInf},
    {"accumulator_dead_volume_m3", "m^3", "V_dead, the gas volume the bladder never gives up",
     &P::accumulator_dead_volume_m3, 0.0, false, kInf},
    {"accumulator_polytropic_exponent", "", "n of p V^n = const: 1.4 adiabatic, 1.0 isothermal",
     &P::accumulator_polytropic_exponent, 1.0, false, 2.0},
};

/// `related`: the keys `key`'s value follows from when it is a default.
using C = CompensatorParameters;

constexpr CompensatorParameterInfo kCompensatorTable[] = {
    {"compensator_pressure_pa", "Pa",
     "p_set, where the compensator starts to cut the displacement (gauge)",
     &C::compensator_pressure_pa, -kInf, false, kInf},
    {"compensator_range_pa", "Pa", "dp_c, the rise from p_set to zero displacement",
     &C::compensator_range_pa, 0.0, true, kInf},
    {"compensator_time_constant_s", "s", "tau_c, the displacement's first-order lag (0: none)",
     &C::compensator_time_constant_s, 0.0, false, kInf},
};

[[noreturn]] void Refuse(std::string_view key, double value, const std::string& rule,
                         std::vector<std::string_view> related = {}) {
  related.insert(related.begin(), key);
  throw SupplyKeyError(std::move(related), fmt::format("[supply] {} = {:g} {}", key, value, rule));
}

void ValidateCompensator(const CompensatorParameters& c, double crack_pa,
                         const SupplyPlantContext& plant) {
  if (!(c.compensator_pressure_pa > plant.tank_pressure_pa))
    Refuse("compensator_pressure_pa", c.compensator_pressure_pa,
           fmt::format("must lie above the tank pressure P_t = {:g} Pa", plant.tank_pressure_pa));
  if (!(c.compensator_range_pa > 0.0))
    Refuse("compensator_range_pa", c.compensator_range_pa, "must be > 0",
           {"compensator_pressure_pa"});
  const double destroked_pa = c.compensator_pressure_pa + c.compensator_range_pa;
  if (!(destroked_pa <= crack_pa))
    Refuse("compensator_pressure_pa", c.compensator_pressure_pa,
           fmt::format("+ compensator_range_pa = {:g} Pa must not exceed the relief's cracking "
                       "pressure relief_cracking_pressure_pa = {:g} Pa: the relief would spill "
                       "the flow the compensator should cut, as heat, and be no safety valve",
                       destroked_pa, crack_pa),
           {"compensator_range_pa", "relief_cracking_pressure_pa"});
}

}  // namespace

std::string_view ToString(SupplyKind kind) {
  switch (kind) {
    case SupplyKind::kConstant:
      return "constant";
    case SupplyKind::kPump:
      return "pump";
    case SupplyKind::kPressureCompensated:
      return "pressure_compensated";
  }
  return "?";
}

std::string SupplyKindList() {
  return "constant (the plant's supply_pressure_pa, ideal), pump (a fixed-displacement pump, "
         "relief valve, supply volume and optional accumulator), pressure_compensated (the same "
         "with a pressure-compensated variable pump)";
}

std::span<const SupplyParameterInfo> SupplyParameterTable() { return kTable; }
std::span<const CompensatorParameterInfo> CompensatorParameterTable() { return kCompensatorTable; }

PumpSupplyParameters Resolved(const PumpSupplyParameters& p, const SupplyPlantContext& plant) {
  PumpSupplyParameters r = p;
  const auto fill = [](double& v, double fallback) {
    if (std::isnan(v)) v = fallback;
  };
  // The working pressure: the compensator's setting, or the relief's.
  double working_pa = plant.supply_pressure_pa;
  if (r.compensator) {
    CompensatorParameters& c = *r.compensator;
    fill(c.compensator_pressure_pa, plant.supply_pressure_pa);
    fill(c.compensator_range_pa, 0.05 * (c.compensator_pressure_pa - plant.tank_pressure_pa));
    working_pa = c.compensator_pressure_pa;
    // A safety relief, 10 % above where the pump has destroked.
    fill(r.relief_cracking_pressure_pa,
         c.compensator_pressure_pa + c.compensator_range_pa +
             0.1 * (c.compensator_pressure_pa - plant.tank_pressure_pa));
  }
  fill(r.relief_cracking_pressure_pa, working_pa);
  fill(r.relief_override_pa, 0.1 * (r.relief_cracking_pressure_pa - plant.tank_pressure_pa));
  fill(r.relief_full_flow_m3_per_s, 2.0 * r.theoretical_flow_m3_s());
  fill(r.supply_bulk_modulus_pa, plant.bulk_modulus_pa);
  fill(r.accumulator_precharge_pa,
       0.7 * (r.compensator ? working_pa : r.relief_cracking_pressure_pa));
  fill(r.accumulator_dead_volume_m3, 0.005 * r.accumulator_volume_m3);
  return r;
}

void Validate(const PumpSupplyParameters& p, const SupplyPlantContext& plant) {
  for (const SupplyParameterInfo& info : kTable) {
    const double v = p.*info.member;
    if (std::isnan(v)) continue;  // a default, checked resolved below
    if (!info.Admits(v))
      ThrowParameterViolation("[supply] ", info.key, v, info.unit, info.Rule(), info.description);
  }
  if (p.compensator)
    for (const CompensatorParameterInfo& info : kCompensatorTable) {
      const double v = (*p.compensator).*info.member;
      if (std::isnan(v)) continue;
      if (!info.Admits(v))
        ThrowParameterViolation("[supply] ", info.key, v, info.unit, info.Rule(), info.description);
    }
  const PumpSupplyParameters r = Resolved(p, plant);
  if (r.compensator) ValidateCompensator(*r.compensator, r.relief_cracking_pressure_pa, plant);
  if (!(r.relief_cracking_pressure_pa > plant.tank_pressure_pa))
    Refuse("relief_cracking_pressure_pa", r.relief_cracking_pressure_pa,
           fmt::format("must lie above the tank pressure P_t = {:g} Pa (the relief would stand "
                       "open)",
                       plant.tank_pressure_pa));
  if (!(r.relief_override_pa > 0.0))
    Refuse("relief_override_pa", r.relief_override_pa, "must be > 0",
           {"relief_cracking_pressure_pa"});
  // A relief that cannot pass the pump's flow fully open lets p_s rise past cracking + override.
  if (!(r.relief_full_flow_m3_per_s >= r.theoretical_flow_m3_s()))
    Refuse("relief_full_flow_m3_per_s", r.relief_full_flow_m3_per_s,
           fmt::format("must be at least the pump's displacement flow D n / (2 pi) = {:.4g} m^3/s: "
                       "a relief that cannot pass it fully open lets the supply rise past "
                       "relief_cracking_pressure_pa + relief_override_pa",
                       r.theoretical_flow_m3_s()),
           {"pump_displacement_m3_per_rev", "pump_speed_rad_s"});
  if (!r.has_accumulator()) return;
  if (!(r.accumulator_precharge_pa < r.relief_cracking_pressure_pa))
    Refuse("accumulator_precharge_pa", r.accumulator_precharge_pa,
           fmt::format("must lie below the relief's cracking pressure relief_cracking_pressure_pa "
                       "= {:g} Pa (the gas would never take oil)",
                       r.relief_cracking_pressure_pa),
           {"relief_cracking_pressure_pa", "accumulator_volume_m3"});
  if (!(r.accumulator_dead_volume_m3 < r.accumulator_volume_m3))
    Refuse("accumulator_dead_volume_m3", r.accumulator_dead_volume_m3,
           fmt::format("must lie below accumulator_volume_m3 = {:g} m^3", r.accumulator_volume_m3),
           {"accumulator_volume_m3"});
}

std::optional<std::string> LeakageLimitsSupply(const PumpSupplyParameters& p,
                                               const SupplyPlantContext& plant) {
  const PumpSupplyParameters r = Resolved(p, plant);
  const bool compensated = r.compensator.has_value();
  const double regulating_pa =
      compensated ? r.compensator->compensator_pressure_pa : r.relief_cracking_pressure_pa;
  const double leak_at_crack_m3_s =
      r.pump_leakage_m3_per_s_pa * (regulating_pa - plant.tank_pressure_pa);
  if (leak_at_crack_m3_s < r.theoretical_flow_m3_s()) return std::nullopt;
  return fmt::format(
      "[supply] the pump leaks {:.4g} m^3/s at the {}, not less than its "
      "displacement flow D n / (2 pi) = {:.4g} m^3/s: its leakage, not the {}, sets the "
      "supply, at most P_t + Q / C_lp = {:.4g} Pa with the valve shut (pump_leakage_m3_per_s_pa, "
      "pump_displacement_m3_per_rev, pump_speed_rad_s)",
      leak_at_crack_m3_s, compensated ? "compensator's set pressure" : "relief's cracking pressure",
      r.theoretical_flow_m3_s(), compensated ? "compensator" : "relief",
      plant.tank_pressure_pa + r.theoretical_flow_m3_s() / r.pump_leakage_m3_per_s_pa);
}

}  // namespace hydroservo
