#include "model/linearize.h"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "model/derived.h"

namespace hydroservo {

TransferFunction PaperEq11() {
  return TransferFunction(Polynomial({9272.0}), Polynomial({1.0, 205.5, 10560.0, 0.0}));
}

Linearization Linearize(const PlantParameters& p, const OperatingPoint& op) {
  Validate(p);
  if (!(std::abs(op.load_pressure_pa) < p.supply_pressure_pa))
    throw std::invalid_argument(fmt::format(
        "operating load pressure {:g} Pa must lie inside (-P_s, P_s)", op.load_pressure_pa));
  Linearization lin;
  const double stiffness = 4.0 * p.bulk_modulus_pa / p.total_volume_m3;
  const double we = p.valve_natural_frequency_rad_s;
  const ValveCoefficients orifice = LinearizeValve(p, op.spool_position_m, op.load_pressure_pa);
  lin.flow_gain_m2_s = orifice.flow_gain_m2_s;
  lin.flow_pressure_m3_per_s_pa = orifice.flow_pressure_m3_per_s_pa;
  // Friction slope of the law the tanh smooths, (F_c + F_s e^{-(v/v_st)^2}) sgn(v) + b v, while
  // moving: sgn(v) dF_s/dv + b, and b in the limit v -> 0 (the Stribeck slope vanishes there).
  // The smoothing's own slope at rest, (F_c + F_s) / v_s, is a numerical device, not damping: with
  // F_c = 50 N and v_s = 1 mm/s it would damp the oil column at 2.3 instead of about 0.09.
  const double v = op.velocity_m_s;
  const double sign = v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0);
  const double stribeck =
      p.stribeck_excess_friction_n * std::exp(-std::pow(v / p.stribeck_velocity_m_s, 2));
  lin.friction_slope_n_s_per_m =
      sign * stribeck * (-2.0 * v / (p.stribeck_velocity_m_s * p.stribeck_velocity_m_s)) +
      p.viscous_friction_n_s_per_m;

  StateSpace& s = lin.model;
  s.a = Eigen::MatrixXd::Zero(5, 5);
  s.b = Eigen::MatrixXd::Zero(5, 1);
  s.c = Eigen::MatrixXd::Zero(1, 5);
  s.d = Eigen::MatrixXd::Zero(1, 1);
  const double m = p.mass_kg, area = p.piston_area_m2;
  s.a(0, 1) = 1.0;
  s.a(1, 0) = -p.spring_stiffness_n_per_m / m;
  s.a(1, 1) = -lin.friction_slope_n_s_per_m / m;
  s.a(1, 2) = area / m;
  s.a(2, 1) = -stiffness * area;
  s.a(2, 2) = -stiffness * (p.leakage_m3_per_s_pa + lin.flow_pressure_m3_per_s_pa);
  s.a(2, 3) = stiffness * lin.flow_gain_m2_s;
  s.a(3, 4) = 1.0;
  s.a(4, 3) = -we * we;
  s.a(4, 4) = -2.0 * p.valve_damping_ratio * we;
  s.b(4, 0) = we * we * p.spool_gain_m_per_v();
  s.c(0, 0) = 1.0;

  // The hydraulic-mechanical part x_v -> x: c K_q A / m over s^3 + a2 s^2 + a1 s + a0.
  const double kc_total = p.leakage_m3_per_s_pa + lin.flow_pressure_m3_per_s_pa;
  const double f = lin.friction_slope_n_s_per_m, k = p.spring_stiffness_n_per_m;
  const double a2 = f / m + stiffness * kc_total;
  const double a1 = stiffness * area * area / m + stiffness * kc_total * f / m + k / m;
  const double a0 = stiffness * kc_total * k / m;
  // With no spring the part is s (s^2 + a2 s + a1): an integrator and the hydraulic pair.
  lin.hydraulic_natural_frequency_rad_s = std::sqrt(a1);
  lin.hydraulic_damping_ratio = a2 / (2.0 * std::sqrt(a1));
  lin.velocity_gain_m_s_per_v =
      p.spool_gain_m_per_v() * stiffness * lin.flow_gain_m2_s * area / m / a1;
  lin.separation = lin.hydraulic_natural_frequency_rad_s / we;
  lin.third_order_fair = a0 == 0.0 && lin.separation >= 3.0;
  // The full transfer function as the product of its two parts, exact where a conversion from
  // the state space would lose digits to the matrix's 1e13 spread of scales.
  const TransferFunction valve(Polynomial({we * we * p.spool_gain_m_per_v()}),
                               Polynomial({1.0, 2.0 * p.valve_damping_ratio * we, we * we}));
  const TransferFunction hydraulic(Polynomial({stiffness * lin.flow_gain_m2_s * area / m}),
                                   Polynomial({1.0, a2, a1, a0}));
  lin.full = Series(valve, hydraulic);
  // P_L from eq. 1 and 5: (s + c K_c) P_L = c (K_q x_v - A s X), X = A P_L / (m s^2 + f s + k).
  // With no spring the free integrator of X is no state P_L sees: s cancels exactly here.
  const double c_kq = stiffness * lin.flow_gain_m2_s;
  const TransferFunction pressure =
      k == 0.0 ? TransferFunction(Polynomial({c_kq, c_kq * f / m}), Polynomial({1.0, a2, a1}))
               : TransferFunction(Polynomial({c_kq, c_kq * f / m, c_kq * k / m}),
                                  Polynomial({1.0, a2, a1, a0}));
  lin.load_pressure = Series(valve, pressure);
  lin.force = Series(TransferFunction(Polynomial({area}), Polynomial({1.0})), lin.load_pressure);
  const double kv = lin.velocity_gain_m_s_per_v;
  lin.third_order =
      TransferFunction(Polynomial({kv * we * we}),
                       Polynomial({1.0, 2.0 * p.valve_damping_ratio * we, we * we, 0.0}));
  return lin;
}

}  // namespace hydroservo
