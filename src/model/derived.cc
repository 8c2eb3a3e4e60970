#include "model/derived.h"

#include <cmath>
#include <cstdint>
#include <stdexcept>

#include <fmt/format.h>
#include <boost/math/tools/toms748_solve.hpp>

#include "model/load_pressure_plant.h"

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

BlockedPiston SolveBlockedPiston(const PlantParameters& p) {
  const LoadPressurePlant plant(p);
  const double open_m = p.max_spool_position_m;
  const double supply_pa = p.supply_pressure_pa;
  // Net flow into the chambers: positive at P_L = 0, -C_tm P_s <= 0 at P_L = P_s.
  const auto net_flow = [&](double pressure_pa) {
    return plant.LoadFlow(open_m, pressure_pa) - p.leakage_m3_per_s_pa * pressure_pa;
  };
  double pressure_pa = supply_pa;
  if (p.leakage_m3_per_s_pa > 0.0) {
    std::uintmax_t iterations = 100;
    const auto [low, high] = boost::math::tools::toms748_solve(
        net_flow, 0.0, supply_pa, net_flow(0.0), net_flow(supply_pa),
        boost::math::tools::eps_tolerance<double>(), iterations);
    if (iterations >= 100)  // cannot happen for a monotone function; guards a silent bad root
      throw std::logic_error("blocked-piston pressure: TOMS 748 did not converge in 100 steps");
    pressure_pa = 0.5 * (low + high);
  }
  return {pressure_pa, p.piston_area_m2 * pressure_pa};
}

ValveCoefficients LinearizeValve(const PlantParameters& p, double spool_position_m,
                                 double load_pressure_pa) {
  if (!(std::abs(load_pressure_pa) < p.supply_pressure_pa)) {
    throw std::invalid_argument(
        fmt::format("load pressure {:g} Pa must lie strictly inside (-P_s, P_s) = (-{:g}, {:g}) Pa",
                    load_pressure_pa, p.supply_pressure_pa, p.supply_pressure_pa));
  }
  if (!(std::abs(spool_position_m) <= p.max_spool_position_m))
    throw std::invalid_argument(
        fmt::format("spool position {0:g} m must lie within the stops [-{1:g}, {1:g}] m",
                    spool_position_m, p.max_spool_position_m));
  // The regularized orifice Q = c0 x d / (d^2 + p_cr^2)^(1/4), d = P_s - sgn(x) P_L, that the
  // model integrates: its slopes, which tend to c0 sqrt(d) and c0 |x| / (2 sqrt(d)) for p_cr -> 0.
  const double c0 = Derive(p).c0;
  const double sign = spool_position_m >= 0.0 ? 1.0 : -1.0;
  const double d = p.supply_pressure_pa - sign * load_pressure_pa;
  const double pcr2 = p.transition_pressure_pa * p.transition_pressure_pa;
  const double r = d * d + pcr2;
  return {c0 * d / std::pow(r, 0.25),
          c0 * std::abs(spool_position_m) * (0.5 * d * d + pcr2) / std::pow(r, 1.25)};
}

}  // namespace hydroservo
