#include "model/supply_unit.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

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
  const auto integral = [&](double from, double to) {
    const double width = (to - from) / kPanels;
    double sum = 0.0;
    for (int k = 0; k < kPanels; ++k) {
      const double mid = from + (k + 0.5) * width;
      for (int i = 0; i < 4; ++i) {
        const double p = mid + 0.5 * width * kNode[i];
        sum += kWeight[i] * 0.5 * width * (p - tank_pa_) * Capacitance(p);
      }
    }
    return sum;
  };
  // C's slope jumps where the accumulator's clamp K has its corners, z = V_L*/V_C = -e, e,
  // 1 - e, 1 + e: the panels end there, so that each integrates a smooth C to round-off.
  std::vector<double> ends{std::min(p_from, p_to)};
  if (p_.has_accumulator()) {
    constexpr double e = kClampBlend;
    for (double z : {-e, e, 1.0 - e, 1.0 + e}) {
      // z = (V_T / V_C) (1 - (p_0a / p_a)^(1/n)), so p_a = p_0a / (1 - z V_C / V_T)^n.
      const double base = 1.0 - z * usable_m3_ / p_.accumulator_volume_m3;
      if (base <= 0.0) continue;
      const double corner_pa =
          precharge_absolute_pa_ / std::pow(base, p_.accumulator_polytropic_exponent) -
          kAtmosphericPa;
      if (corner_pa > ends.front() && corner_pa < std::max(p_from, p_to)) ends.push_back(corner_pa);
    }
  }
  ends.push_back(std::max(p_from, p_to));
  double sum = 0.0;
  for (std::size_t k = 1; k < ends.size(); ++k) sum += integral(ends[k - 1], ends[k]);
  return p_to >= p_from ? sum : -sum;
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
