#pragma once
// Every controller kind on the random presses of random_press.h: the same press (its draws are
// RandomPress's, so a seed names the same cylinder, valve and sampling in both), its loop drawn
// again from a stream of its own among the kinds the plant runs.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "study/test/random_press.h"

namespace hydroservo::random_press {

/// The kinds RandomLoop draws. feedback_linearization inverts the paper plant's orifice and
/// press_cycle reads the two chambers' pressures: each plant refuses the other's
/// (sampled_law_controller.cc, press_cycle_controller.cc; README, "The two-chamber plant"), so
/// they are drawn on their own plant alone.
inline std::vector<std::string> LoopKindsOn(bool two_chamber) {
  std::vector<std::string> kinds{"pd_microcontroller",
                                 "pd_continuous",
                                 "pid_microcontroller",
                                 "pid_continuous",
                                 "state_feedback_microcontroller",
                                 "sliding_mode_microcontroller",
                                 "sliding_mode_continuous"};
  if (two_chamber) {
    kinds.push_back("press_cycle");
  } else {
    kinds.push_back("feedback_linearization_microcontroller");
    kinds.push_back("feedback_linearization_continuous");
  }
  return kinds;
}

/// The press cycle on d's two-chamber press: a workpiece inside the stroke, the approach and
/// return PID at d's crossover with Kd, a force PI on the oil columns' and the workpiece's force
/// rate K_F (press_cycle_controller.h: F' (1 + k_h / k_w) = (A1 beta / V1) Q_PA + (A2 beta / V2)
/// Q_BT at the press point), crossing over at a quarter of the slowest of the valve, half the
/// piston's mode on the oil and the workpiece, and the sampling's limit.
inline void PressCycle(PressDraw& d, double kd_v_s_per_m, double filter_s, std::mt19937_64& rng) {
  const auto uniform = [&](double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  };
  const LoopDesign& g = d.design;
  Scenario& s = d.scenario;
  TwoChamberOptions& plant = std::get<TwoChamberOptions>(s.plant);
  const TwoChamberParameters& p = plant.parameters;
  const double hs = p.half_stroke_m, a1 = p.cap_area_m2, a2 = p.rod_side_area_m2;
  const double force_n = uniform(0.2, 0.6) * a1 * p.supply_pressure_pa;
  // A fifth of the full-opening speed, slow enough that the approach's acceleration (the ramp's
  // corner through the loop, m v w_c) stays below a tenth of the contact force.
  const double contact_n = 0.3 * force_n;
  const double speed_m_s = std::min(0.2 * 10.0 * g.flow_per_volt_m3_s / a1,
                                    0.1 * contact_n / (g.mass_kg * g.crossover_rad_s));
  // Within 0.3 s of the start, between a fifth and 60 % of the half stroke.
  const double workpiece_m = std::min(uniform(0.2, 0.6) * hs, 0.3 * speed_m_s);
  const double v1_m3 = p.cap_dead_volume_m3 + a1 * (hs + workpiece_m);
  const double v2_m3 = p.rod_dead_volume_m3 + a2 * (hs - workpiece_m);
  const double oil_n_per_m = g.bulk_modulus_pa * (a1 * a1 / v1_m3 + a2 * a2 / v2_m3);
  // Stiff enough that the press point lies a quarter of the way to the stroke's end at most.
  const double workpiece_n_per_m =
      std::max(oil_n_per_m * std::exp(uniform(std::log(0.1), std::log(10.0))),
               4.0 * force_n / (hs - workpiece_m));
  ExternalForce& workpiece = plant.external_force.terms.front();
  workpiece.kind = ExternalForceKind::kWorkpiece;
  workpiece.workpiece_position_m = workpiece_m;
  workpiece.workpiece_stiffness_n_per_m = workpiece_n_per_m;
  const double force_rate_n_s_per_v = g.bulk_modulus_pa * (a1 / v1_m3 + a2 / v2_m3) *
                                      g.flow_per_volt_m3_s /
                                      (1.0 + oil_n_per_m / workpiece_n_per_m);
  // The integrator K_F / s holds below the piston's mode on the oil and the workpiece.
  const double contact_rad_s = std::sqrt((oil_n_per_m + workpiece_n_per_m) / g.mass_kg);
  const double pi = std::acos(-1.0);
  const double force_rad_s =
      0.25 * std::min({g.valve_rad_s, 0.5 * contact_rad_s, 2.0 * pi / (20.0 * g.sample_period_s)});
  PressCycleOptions c;
  c.sample_period_s = g.sample_period_s;
  c.dac_bits = g.dac_bits;
  c.derivative_filter_time_constant_s = filter_s;
  c.kp_v_per_m = g.kp_v_per_m;
  c.ki_v_per_m_s = 0.0;
  c.kd_v_s_per_m = kd_v_s_per_m;
  c.force_kp_v_per_n = force_rad_s / force_rate_n_s_per_v;
  c.force_ki_v_per_n_s = 0.25 * force_rad_s * c.force_kp_v_per_n;
  c.press_force_n = force_n;
  c.contact_force_n = contact_n;
  c.press_position_m = workpiece_m + 2.0 * force_n / workpiece_n_per_m;
  c.dwell_s = std::max(0.05, 5.0 / force_rad_s);
  c.dwell_band_n = 0.02 * force_n;
  c.return_position_m = 0.0;
  c.return_speed_m_s = speed_m_s;
  s.controller = c;
  // The approach runs past the workpiece: contact, not the ramp's end, ends it.
  const double past_m = workpiece_m + 0.5 * (hs - workpiece_m);
  s.reference = Reference::Ramp({0.0, speed_m_s, 0.0, past_m});
  const double press_m = workpiece_m + force_n / workpiece_n_per_m;
  s.duration_s = workpiece_m / speed_m_s + 8.0 / g.crossover_rad_s + 12.0 / force_rad_s +
                 c.dwell_s + press_m / speed_m_s + 8.0 / g.crossover_rad_s;
  s.output_step_s = std::min(1e-3, s.duration_s / 200.0);
  // The balances' grid resolves the piston on the workpiece too, a stiffer mode than the oil's.
  d.balance_step_s =
      std::min(s.output_step_s, 0.2 / std::max({g.valve_rad_s, g.hydraulic_rad_s, contact_rad_s}));
}

/// The press of RandomPress(seed) with a loop of any kind its plant runs, designed for the same
/// crossover w_c: the PD and PID with a derivative Kd = (0.05-0.3) Kp / w_c (a zero above 3 w_c
/// that damps the oil column; filtered at a fifth of w_c's period when sampled); state feedback
/// with Kx = Kp, Kv as that Kd and a pressure feedback that adds a damping ratio of 0.05-0.3 to
/// the oil column as a leakage would; sliding mode with lambda = w_c and K_v the valve and
/// cylinder's (its boundary layer adds a fifth to Kp); feedback linearization at k = w_c; the
/// press cycle with a workpiece (stiffness 0.1-10 times the oil column's) inside the stroke,
/// approached at up to a fifth of the full-opening speed, pressed at 20-60 % of the stall force
/// by a force PI crossing over at w_c's share of the valve, the piston's mode on the oil and the
/// workpiece and the sampling, dwelling 5 of its
/// time constants, returning to mid-stroke.
inline PressDraw RandomLoop(std::uint64_t seed) {
  PressDraw d = RandomPress(seed);
  const LoopDesign& g = d.design;
  std::mt19937_64 rng(seed ^ 0x6c6f6f70'6b696e64ULL);  // "loopkind": apart from the press's
  const auto uniform = [&](double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  };
  const std::vector<std::string> kinds = LoopKindsOn(g.two_chamber);
  const std::string kind =
      kinds[std::uniform_int_distribution<std::size_t>(0, kinds.size() - 1)(rng)];
  const double kd_v_s_per_m = uniform(0.05, 0.3) * g.kp_v_per_m / g.crossover_rad_s;
  const double filter_s = 0.2 / g.crossover_rad_s;
  const double velocity_gain_m_s_per_v = g.flow_per_volt_m3_s / g.area_m2;
  const double pressure_damping = uniform(0.05, 0.3);
  const double switching_gain_v = uniform(0.1, 1.0);
  Scenario& s = d.scenario;

  const auto sampled = [&](LawOptions law) {
    MicrocontrollerLawOptions c;
    c.law = law;
    c.sample_period_s = g.sample_period_s;
    c.dac_bits = g.dac_bits;
    c.derivative_filter_time_constant_s = filter_s;
    return c;
  };
  LawOptions law;
  law.kp_v_per_m = g.kp_v_per_m;
  law.ki_v_per_m_s = 0.2 * g.crossover_rad_s * g.kp_v_per_m;
  law.kd_v_s_per_m = kd_v_s_per_m;
  if (kind == "pd_microcontroller") {
    MicrocontrollerPdOptions c;
    c.kp_v_per_m = g.kp_v_per_m;
    c.kd_v_s_per_m = kd_v_s_per_m;
    c.sample_period_s = g.sample_period_s;
    c.dac_bits = g.dac_bits;
    c.derivative_filter_time_constant_s = filter_s;
    s.controller = c;
  } else if (kind == "pd_continuous") {
    ContinuousPdOptions c;
    c.kp_v_per_m = g.kp_v_per_m;
    c.kd_v_s_per_m = kd_v_s_per_m;
    s.controller = c;
  } else if (kind == "pid_microcontroller") {
    s.controller = sampled(law);
  } else if (kind == "pid_continuous") {
    s.controller = ContinuousLawOptions{law};
  } else if (kind == "state_feedback_microcontroller") {
    // A pressure feedback Kpl is a leakage Kq Kpl across the piston: the oil column's damping
    // ratio grows by (Kq Kpl / A) sqrt(beta m / V_t) / 2, V_t both chambers'.
    law.kind = LawKind::kStateFeedback;
    law.kx_v_per_m = g.kp_v_per_m;
    law.kv_v_s_per_m = kd_v_s_per_m;
    law.kpl_v_per_pa =
        2.0 * pressure_damping * g.area_m2 /
        (g.flow_per_volt_m3_s * std::sqrt(g.bulk_modulus_pa * g.mass_kg / (2.0 * g.volume_m3)));
    s.controller = sampled(law);
  } else if (kind.rfind("sliding_mode", 0) == 0) {
    // Inside the boundary layer phi the switching term is K / phi (lambda e - v): phi = 5 K K_v
    // adds a fifth to Kp = lambda / K_v and a derivative of Kd K_v = 0.2.
    law.kind = LawKind::kSlidingMode;
    law.lambda_per_s = g.crossover_rad_s;
    law.velocity_gain_m_s_per_v = velocity_gain_m_s_per_v;
    law.switching_gain_v = switching_gain_v;
    law.boundary_layer_m_s = 5.0 * switching_gain_v * velocity_gain_m_s_per_v;
    if (kind == "sliding_mode_continuous")
      s.controller = ContinuousLawOptions{law};
    else
      s.controller = sampled(law);
  } else if (kind.rfind("feedback_linearization", 0) == 0) {
    law.kind = LawKind::kFeedbackLinearization;
    law.linearization_gain_per_s = g.crossover_rad_s;
    if (kind == "feedback_linearization_continuous")
      s.controller = ContinuousLawOptions{law};
    else
      s.controller = sampled(law);
  } else {
    PressCycle(d, kd_v_s_per_m, filter_s, rng);
  }
  d.summary += "; loop drawn again: " + kind;
  return d;
}

}  // namespace hydroservo::random_press
