#include "model/supply_unit.h"

#include <stdexcept>

#include <fmt/format.h>

namespace hydroservo {

SupplyUnit::SupplyUnit(const PumpSupplyParameters& resolved, const SupplyPlantContext& plant)
    : p_(resolved),
      tank_pa_(plant.tank_pressure_pa),
      p_cr2_(plant.transition_pressure_pa * plant.transition_pressure_pa),
      theoretical_m3_s_(resolved.theoretical_flow_m3_s()),
      check_d2_(1e-6 * theoretical_m3_s_ * theoretical_m3_s_),
      inv_override_(1.0 / resolved.relief_override_pa),
      relief_gain_(resolved.relief_full_flow_m3_per_s /
                   std::sqrt(resolved.relief_cracking_pressure_pa + resolved.relief_override_pa -
                             plant.tank_pressure_pa)),
      line_capacitance_(resolved.supply_volume_m3 / resolved.supply_bulk_modulus_pa),
      usable_m3_(resolved.accumulator_volume_m3 - resolved.accumulator_dead_volume_m3),
      precharge_absolute_pa_(resolved.accumulator_precharge_pa + kAtmosphericPa),
      inv_exponent_(1.0 / resolved.accumulator_polytropic_exponent),
      compensator_lag_(resolved.has_compensator_lag()),
      compensator_set_pa_(resolved.compensator ? resolved.compensator->compensator_pressure_pa
                                               : 0.0),
      inv_compensator_range_(resolved.compensator ? 1.0 / resolved.compensator->compensator_range_pa
                                                  : 0.0),
      inv_compensator_tau_(
          compensator_lag_ ? 1.0 / resolved.compensator->compensator_time_constant_s : 0.0) {}

double SupplyUnit::StaticPressure(const std::function<double(double)>& draw_at) const {
  const auto inflow = [&](double p) { return NetInflow(p, p, draw_at(p)); };
  double low = tank_pa_;
  if (inflow(low) <= 0.0) return low;
  const double crack = p_.relief_cracking_pressure_pa;
  double excess = crack + p_.relief_override_pa - tank_pa_;
  double high = tank_pa_ + excess;
  while (inflow(high) > 0.0) {
    excess *= 2.0;
    high = tank_pa_ + excess;
    if (excess > 1e3 * (crack - tank_pa_))
      throw std::invalid_argument(fmt::format(
          "[supply]: no static supply pressure up to {:g} Pa: the pump's flow exceeds what the "
          "relief valve and the valve pass (raise relief_full_flow_m3_per_s)",
          high));
  }
  // Halving [low, high] until no double lies between them.
  for (;;) {
    const double mid = 0.5 * (low + high);
    if (mid <= low || mid >= high) break;
    (inflow(mid) > 0.0 ? low : high) = mid;
  }
  return 0.5 * (low + high);
}

double SupplyUnit::StoredEnergyChange(double p_from, double p_to) const {
  // 4-point Gauss-Legendre nodes and weights on [-1, 1].
  constexpr double kNode[] = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563,
                              0.8611363115940526};
  constexpr double kWeight[] = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461,
                                0.3478548451374538};
  constexpr int kPanels = 64;
  const double width = (p_to - p_from) / kPanels;
  double sum = 0.0;
  for (int k = 0; k < kPanels; ++k) {
    const double mid = p_from + (k + 0.5) * width;
    for (int i = 0; i < 4; ++i) {
      const double p = mid + 0.5 * width * kNode[i];
      sum += kWeight[i] * 0.5 * width * (p - tank_pa_) * Capacitance(p);
    }
  }
  return sum;
}

DerivedSection DescribeSupply(const SupplyOptions& supply, const SupplyPlantContext& plant) {
  Validate(supply.pump, plant);
  const PumpSupplyParameters r = Resolved(supply.pump, plant);
  DerivedSection s{
      fmt::format("supply unit ([supply] kind = \"{}\")", ToString(supply.kind)), {}, {}};
  for (const SupplyParameterInfo& info : SupplyParameterTable())
    s.rows.push_back({std::string(info.key), r.*info.member, std::string(info.unit),
                      std::string(info.description) +
                          (std::isnan(supply.pump.*info.member) ? " (default)" : "")});
  if (r.compensator)
    for (const CompensatorParameterInfo& info : CompensatorParameterTable())
      s.rows.push_back(
          {std::string(info.key), (*r.compensator).*info.member, std::string(info.unit),
           std::string(info.description) +
               (std::isnan((*supply.pump.compensator).*info.member) ? " (default)" : "")});
  const SupplyUnit unit(r, plant);
  s.rows.push_back(
      {"pump_theoretical_flow_m3_s", r.theoretical_flow_m3_s(), "m^3/s", "D n / (2 pi)"});
  s.rows.push_back({"supply_pressure_valve_shut_pa",
                    unit.StaticPressure([](double) { return 0.0; }), "Pa",
                    r.compensator ? "where the compensated pump's flow meets the leakage and the "
                                    "relief with the valve shut"
                                  : "where the relief passes the pump's flow with the valve shut"});
  return s;
}

}  // namespace hydroservo
