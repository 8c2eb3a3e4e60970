#include "model/derived.h"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace hydroservo {

DerivedQuantities Derive(const PlantParameters& p) {
  DerivedQuantities d{};
  d.c0 = p.discharge_coefficient * p.area_gradient_m / std::sqrt(p.density_kg_m3);
  const double stiffness = 4.0 * p.bulk_modulus_pa / p.total_volume_m3;
  d.gamma = stiffness * d.c0;
  d.alpha = stiffness * p.piston_area_m2;
  d.beta = stiffness * p.leakage_m3_per_s_pa;
  d.max_flow_m3_s = d.c0 * p.max_spool_position_m * std::sqrt(p.supply_pressure_pa);
  d.no_load_speed_m_s = d.max_flow_m3_s / p.piston_area_m2;
  d.hydraulic_natural_frequency_rad_s =
      std::sqrt(stiffness * p.piston_area_m2 * p.piston_area_m2 / p.mass_kg);
  d.stall_force_n = p.supply_pressure_pa * p.piston_area_m2;
  return d;
}

ValveCoefficients LinearizeValve(const PlantParameters& p, double spool_position_m,
                                 double load_pressure_pa) {
  if (!(std::abs(load_pressure_pa) < p.supply_pressure_pa)) {
    throw std::invalid_argument(
        fmt::format("load pressure {:g} Pa must lie strictly inside (-P_s, P_s) = (-{:g}, {:g}) Pa",
                    load_pressure_pa, p.supply_pressure_pa, p.supply_pressure_pa));
  }
  const double c0 = Derive(p).c0;
  const double sign = spool_position_m >= 0.0 ? 1.0 : -1.0;
  const double drop_pa = p.supply_pressure_pa - sign * load_pressure_pa;
  return {c0 * std::sqrt(drop_pa), c0 * std::abs(spool_position_m) / (2.0 * std::sqrt(drop_pa))};
}

}  // namespace hydroservo
