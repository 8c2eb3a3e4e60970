#include "model/two_chamber_derived.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

#include <fmt/format.h>
#include <boost/math/tools/toms748_solve.hpp>

#include "model/two_chamber_plant.h"

namespace hydroservo {
namespace {

// Full-opening speed through two edges in series with the piston: see TwoChamberDerived.
double SeriesSpeed(double orifice_gain, double in_area_m2, double out_area_m2, double in_open_m,
                   double out_open_m, double supply_pa, double tank_pa) {
  const double drive = in_area_m2 * supply_pa - out_area_m2 * tank_pa;
  if (!(drive > 0.0)) return 0.0;
  const double resistance = std::pow(in_area_m2, 3) / (in_open_m * in_open_m) +
                            std::pow(out_area_m2, 3) / (out_open_m * out_open_m);
  return orifice_gain * std::sqrt(drive / resistance);
}

// The root of a decreasing net inflow on [low, high], or the end it is pinned to.
template <class F>
double DecreasingRoot(F net_inflow, double low_pa, double high_pa, const char* chamber) {
  const double at_low = net_inflow(low_pa);
  const double at_high = net_inflow(high_pa);
  if (at_low == 0.0 && at_high == 0.0)
    throw std::invalid_argument(fmt::format(
        "the {} chamber of the blocked piston is sealed (no open edge, no leakage): its pressure "
        "is undetermined",
        chamber));
  if (at_low <= 0.0) return low_pa;    // drained to the cavitation floor
  if (at_high >= 0.0) return high_pa;  // filled to the supply
  std::uintmax_t iterations = 100;
  const auto [lo, hi] =
      boost::math::tools::toms748_solve(net_inflow, low_pa, high_pa, at_low, at_high,
                                        boost::math::tools::eps_tolerance<double>(), iterations);
  if (iterations >= 100)  // cannot happen for a monotone function; guards a silent bad root
    throw std::logic_error("blocked-chamber pressure: TOMS 748 did not converge in 100 steps");
  return 0.5 * (lo + hi);
}

}  // namespace

double HydraulicFrequencyRadS(const TwoChamberParameters& p, double position_m) {
  const double cap_m3 = p.cap_dead_volume_m3 + p.cap_area_m2 * (p.half_stroke_m + position_m);
  const double rod_m3 = p.rod_dead_volume_m3 + p.rod_side_area_m2 * (p.half_stroke_m - position_m);
  return std::sqrt(
      p.bulk_modulus_pa / p.mass_kg *
      (p.cap_area_m2 * p.cap_area_m2 / cap_m3 + p.rod_side_area_m2 * p.rod_side_area_m2 / rod_m3));
}

TwoChamberDerived DeriveTwoChamber(const TwoChamberParameters& p) {
  Validate(p);
  TwoChamberDerived d{};
  d.mid_stroke_frequency_rad_s = HydraulicFrequencyRadS(p, 0.0);
  // d/dx (A1^2/V1 + A2^2/V2) = -A1^3/V1^2 + A2^3/V2^2 = 0 at V2 = q V1, q = (A2/A1)^(3/2); V1 and
  // V2 are linear in x, so x follows in closed form.
  const double a1 = p.cap_area_m2;
  const double a2 = p.rod_side_area_m2;
  const double l = p.half_stroke_m;
  const double q = std::pow(a2 / a1, 1.5);
  const double stationary_m =
      (p.rod_dead_volume_m3 + a2 * l - q * (p.cap_dead_volume_m3 + a1 * l)) / (a2 + q * a1);
  d.min_frequency_position_m = std::clamp(stationary_m, -l, l);
  d.min_frequency_rad_s = HydraulicFrequencyRadS(p, d.min_frequency_position_m);

  const double gain =
      p.discharge_coefficient * p.area_gradient_m * std::sqrt(2.0 / p.density_kg_m3);
  const double open_m = p.max_spool_position_m;
  d.extend_speed_m_s = SeriesSpeed(gain, a1, a2, open_m + p.lap_pa_m, open_m + p.lap_bt_m,
                                   p.supply_pressure_pa, p.tank_pressure_pa);
  d.retract_speed_m_s = SeriesSpeed(gain, a2, a1, open_m + p.lap_pb_m, open_m + p.lap_at_m,
                                    p.supply_pressure_pa, p.tank_pressure_pa);
  d.extend_stall_force_n = a1 * p.supply_pressure_pa - a2 * p.tank_pressure_pa;
  d.retract_stall_force_n = a2 * p.supply_pressure_pa - a1 * p.tank_pressure_pa;
  return d;
}

BlockedChambers SolveBlockedChambers(const TwoChamberParameters& p, double spool_position_m) {
  const TwoChamberPlant plant(p);
  if (!(std::abs(spool_position_m) <= p.max_spool_position_m))
    throw std::invalid_argument(
        fmt::format("spool position {0:g} m must lie within the stops [-{1:g}, {1:g}] m",
                    spool_position_m, p.max_spool_position_m));
  const double low_pa = p.cavitation_pressure_pa;
  const double high_pa = p.supply_pressure_pa;
  const double ci = p.internal_leakage_m3_per_s_pa;
  const double ce = p.external_leakage_m3_per_s_pa;
  const auto flows = [&](double cap_pa, double rod_pa) {
    return plant.Flows(spool_position_m, cap_pa, rod_pa);
  };
  const auto rod_for_cap = [&](double cap_pa) {
    return DecreasingRoot(
        [&](double rod_pa) {
          const auto q = flows(cap_pa, rod_pa);
          return q.pb - q.bt + ci * (cap_pa - rod_pa) - ce * rod_pa;
        },
        low_pa, high_pa, "rod");
  };
  const double cap_pa = DecreasingRoot(
      [&](double cap_pa) {
        const double rod_pa = rod_for_cap(cap_pa);
        const auto q = flows(cap_pa, rod_pa);
        return q.pa - q.at - ci * (cap_pa - rod_pa) - ce * cap_pa;
      },
      low_pa, high_pa, "cap");
  const double rod_pa = rod_for_cap(cap_pa);
  const auto q = flows(cap_pa, rod_pa);
  return {cap_pa, rod_pa, p.cap_area_m2 * cap_pa - p.rod_side_area_m2 * rod_pa, q.pa + q.pb};
}

double NullLeakageFlow(const TwoChamberParameters& p) {
  Validate(p);
  if (std::max({p.lap_pa_m, p.lap_at_m, p.lap_pb_m, p.lap_bt_m}) <= 0.0) return 0.0;
  return SolveBlockedChambers(p, 0.0).supply_flow_m3_s;
}

}  // namespace hydroservo
