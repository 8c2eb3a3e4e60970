#pragma once
// Random but physical presses and loops, for the property suite (random_press_test.cc): sizes
// from a 20 mm bench cylinder to a 200 mm press, so that a defect hiding where a press differs
// from the shipped examples shows up on some seed.

#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>

#include "simulation/scenario.h"

namespace hydroservo::random_press {

/// The loop's design quantities the generator derived, for a controller drawn on the same press
/// (random_loop.h).
struct LoopDesign {
  bool two_chamber;
  double kp_v_per_m;          ///< crossover at w_c for the valve and cylinder's K_v / s
  double crossover_rad_s;     ///< w_c
  double valve_rad_s;         ///< w_e
  double hydraulic_rad_s;     ///< w_h of the oil column at mid-stroke
  double flow_per_volt_m3_s;  ///< the valve's flow gain per volt of command about centre
  double area_m2;             ///< the cap side's (both sides' on the paper's plant)
  double volume_m3;           ///< one chamber's at mid-stroke
  double mass_kg;
  double bulk_modulus_pa;
  double sample_period_s;
  int dac_bits;
};

/// What the generator drew, in a press engineer's terms, for the failure message.
struct PressDraw {
  std::uint64_t seed;
  std::string summary;  ///< "two_chamber, bore 63 mm, rod ratio 0.5, stroke 400 mm, ..."
  Scenario scenario;
  /// The output step the oil and energy balances integrate on (balances.h), finer than the
  /// scenario's.
  double balance_step_s = 0.0;
  LoopDesign design;
};

/// One press from `seed`: bore 20-200 mm, rod ratio 0.3-0.8 (two-chamber), stroke 50 mm-2 m,
/// supply 5-35 MPa, a valve of 5-200 L/min (at 35 bar per edge) and 20-200 Hz, mass 1-5000 kg (no
/// lighter than a 100 mm steel piston of the bore), ADC 10-16 bits at 0.5-10 kHz, PWM 8-12 bits;
/// the paper's load-pressure plant or the two-chamber one; a microcontroller PD, a continuous PD or
/// a microcontroller PID whose proportional gain puts the loop's crossover a quarter below the
/// slowest of the valve, the hydraulics and the sample rate's limit; a step of 10-40 % of the half
/// stroke from mid-stroke.
inline PressDraw RandomPress(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const auto uniform = [&](double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  };
  const auto log_uniform = [&](double lo, double hi) {
    return std::exp(uniform(std::log(lo), std::log(hi)));
  };
  const double pi = std::acos(-1.0);
  const double bore_m = log_uniform(0.02, 0.2);
  const double rod_ratio = uniform(0.3, 0.8);
  const double half_stroke_m = 0.5 * log_uniform(0.05, 2.0);
  const double supply_pa = uniform(5e6, 35e6);
  const double rated_flow_m3_s = log_uniform(5.0, 200.0) / 60000.0;  // L/min at 35 bar per edge
  const double valve_hz = log_uniform(20.0, 200.0);
  const double bore_area_m2 = pi * bore_m * bore_m / 4.0;
  // At least a steel piston 100 mm thick: a 200 mm bore's weighs 25 kg, not 1.
  const double mass_kg = log_uniform(std::max(1.0, 7800.0 * bore_area_m2 * 0.1), 5000.0);
  const int adc_bits = std::uniform_int_distribution<int>(10, 16)(rng);
  const double sample_hz = log_uniform(500.0, 10000.0);
  const bool two_chamber = uniform(0.0, 1.0) < 0.7;
  const int controller = std::uniform_int_distribution<int>(0, 2)(rng);
  const double step_share = uniform(0.1, 0.4);
  const double dead_share = uniform(0.05, 0.5);  // dead volume per chamber over its swept one
  const int dac_bits =
      std::array<int, 4>{8, 10, 11, 12}[std::uniform_int_distribution<int>(0, 3)(rng)];

  const double cap_m2 = bore_area_m2;
  const double rod_m2 = cap_m2 - pi * std::pow(rod_ratio * bore_m, 2) / 4.0;
  const double spool_m = 5e-4;
  const double density = 870.0, cd = 0.61, beta = 1.4e9;
  const double per_edge_drop_pa = 35e5;
  // Q = C_d w x_v,max sqrt(2 dp / rho) at the rated drop per edge.
  const double gradient_m =
      rated_flow_m3_s / (cd * spool_m * std::sqrt(2.0 * per_edge_drop_pa / density));
  const double w_e = 2.0 * pi * valve_hz;

  // The keys both plants' parameters share.
  const auto common = [&](auto& p) {
    p.half_stroke_m = half_stroke_m;
    p.supply_pressure_pa = supply_pa;
    p.bulk_modulus_pa = beta;
    p.area_gradient_m = gradient_m;
    p.mass_kg = mass_kg;
    p.max_spool_position_m = spool_m;
    p.valve_natural_frequency_rad_s = w_e;
    p.coulomb_friction_n = 2e-3 * supply_pa * cap_m2;  // seal preload, 0.2 % of stall
  };
  Scenario s;
  double area_m2 = cap_m2, volume_m3 = 0.0, flow_gain = 0.0;
  if (two_chamber) {
    TwoChamberOptions o;
    TwoChamberParameters& p = o.parameters;
    common(p);
    p.cap_area_m2 = cap_m2;
    p.rod_side_area_m2 = rod_m2;
    p.cap_dead_volume_m3 = dead_share * cap_m2 * 2.0 * half_stroke_m;
    p.rod_dead_volume_m3 = dead_share * rod_m2 * 2.0 * half_stroke_m;
    p.viscous_friction_n_s_per_m = 0.0;
    p.internal_leakage_m3_per_s_pa = 1e-13 * cap_m2 / 1.2566e-3;
    s.plant = o;
    volume_m3 = p.cap_dead_volume_m3 + cap_m2 * half_stroke_m;
    flow_gain = cd * gradient_m * std::sqrt(supply_pa / density);  // per edge at P_s / 2
  } else {
    PlantParameters p;
    // The paper's C_0 has no 2 under the root: the valve gives the rated flow at 70 bar across
    // both edges, the same gradient.
    common(p);
    p.piston_area_m2 = cap_m2;
    p.total_volume_m3 = (1.0 + dead_share) * cap_m2 * 2.0 * half_stroke_m;
    p.leakage_m3_per_s_pa = 1e-12 * cap_m2 / 2.4e-4;
    p.end_stop_damping_n_s_per_m2 = 7e8;
    s.plant = p;
    volume_m3 = p.total_volume_m3 / 2.0;
    flow_gain = cd * p.area_gradient_m * std::sqrt(supply_pa / density);
  }
  // The slowest of the valve, the oil column and the sampling limits the crossover.
  const double w_h = std::sqrt(2.0 * beta * area_m2 * area_m2 / (volume_m3 * mass_kg));
  const double w_c = 0.25 * std::min({w_e, 0.5 * w_h, 2.0 * pi * sample_hz / 20.0});
  const double k_u = spool_m / 10.0;
  const double kp_v_per_m = w_c * area_m2 / (k_u * flow_gain);

  s.sensor.adc_bits = adc_bits;
  const double period_s = 1.0 / sample_hz;
  const char* controller_name = "";
  if (controller == 0) {
    MicrocontrollerPdOptions c;
    c.kp_v_per_m = kp_v_per_m;
    c.kd_v_s_per_m = 0.0;
    c.sample_period_s = period_s;
    c.dac_bits = dac_bits;
    s.controller = c;
    controller_name = "pd_microcontroller";
  } else if (controller == 1) {
    ContinuousPdOptions c;
    c.kp_v_per_m = kp_v_per_m;
    c.kd_v_s_per_m = 0.0;
    s.controller = c;
    controller_name = "pd_continuous";
  } else {
    MicrocontrollerLawOptions c;
    c.law.kind = LawKind::kPid;
    c.law.kp_v_per_m = kp_v_per_m;
    c.law.ki_v_per_m_s = 0.2 * w_c * kp_v_per_m;
    c.law.kd_v_s_per_m = 0.0;
    c.law.velocity_feedforward_v_s_per_m = 0.0;
    c.sample_period_s = period_s;
    c.dac_bits = dac_bits;
    s.controller = c;
    controller_name = "pid_microcontroller";
  }
  const double step_m = step_share * half_stroke_m;
  s.reference = Reference::Step({0.0, step_m, 0.0});
  // Long enough for eight crossover time constants, at least 0.2 s.
  s.duration_s = std::max(0.2, 8.0 / w_c);
  s.output_step_s = std::min(1e-3, s.duration_s / 200.0);
  s.solver.max_steps = 2'000'000;

  // A fifth of a radian of the valve and of the oil column: the trapezoid errs by (h w)^2 / 12 of
  // a mode's swing.
  PressDraw d{seed,
              "",
              s,
              std::min(s.output_step_s, 0.2 / std::max(w_e, w_h)),
              {two_chamber, kp_v_per_m, w_c, w_e, w_h, flow_gain * k_u, area_m2, volume_m3, mass_kg,
               beta, period_s, dac_bits}};
  d.summary = std::string(two_chamber ? "two_chamber" : "load_pressure") + ", bore " +
              std::to_string(bore_m * 1e3) + " mm, rod ratio " + std::to_string(rod_ratio) +
              ", stroke " + std::to_string(2e3 * half_stroke_m) + " mm, supply " +
              std::to_string(supply_pa * 1e-6) + " MPa, valve " +
              std::to_string(rated_flow_m3_s * 6e4) + " L/min at " + std::to_string(valve_hz) +
              " Hz, mass " + std::to_string(mass_kg) + " kg, " + std::to_string(adc_bits) +
              "-bit ADC at " + std::to_string(sample_hz) + " Hz, " + controller_name + " Kp " +
              std::to_string(kp_v_per_m) + " V/m";
  return d;
}

}  // namespace hydroservo::random_press
