#pragma once
// The oil and energy balances of a run, from its recorded signals alone, for the property suite
// (random_press_test.cc). Each law is integrated over the run by the trapezoid rule on the output
// grid, once on every sample and once on every other one: the trapezoid's error falls as h^2, so
// the two residuals' difference is three times the fine one's quadrature error (Richardson), the
// figure a residual is judged against beside the solver's.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "model/load_pressure_plant.h"
#include "model/two_chamber_plant.h"
#include "simulation/scenario.h"
#include "simulation/signal_log.h"

namespace hydroservo::balances {

/// One law's two sides over the run.
struct Balance {
  std::string name;
  double residual = 0.0;  ///< left side minus right side, trapezoids on every sample
  /// A bound on the trapezoid's error of `residual`: per pair of intervals, |coarse - fine|, the
  /// pair's trapezoid on its ends against the two of its halves. For a smooth integrand the fine
  /// error is a third of that; for a kink (a slope jumping by D at c within a half h long: error D
  /// c (h - c) / 2 against |coarse - fine| = D c h / 2) at most all of it.
  double quadrature_bound = 0.0;
  /// What one solver step's accepted local error can add to `residual`: the law's weight on a
  /// state times that state's tolerance, atol + rtol |y|, the largest over the run.
  double step_error = 0.0;
  double scale = 0.0;      ///< the sum of the terms' magnitudes: the oil or energy moved
  double skipped_s = 0.0;  ///< time left out, where the law does not hold (Step::holds)
};

/// A state's error tolerance in a solver step, atol + rtol |y|, by the plant's state slot.
struct StateTolerance {
  double relative;
  std::vector<double> absolute;
  double operator()(int state, double value) const {
    return absolute[static_cast<std::size_t>(state)] + relative * std::abs(value);
  }
};

/// The largest of weight(i) tolerance(state, y[i]) over the samples.
template <class WeightFn>
double StepError(const StateTolerance& tolerance, int state, std::span<const double> y,
                 WeightFn weight) {
  double worst = 0.0;
  for (std::size_t i = 0; i < y.size(); ++i)
    worst = std::max(worst, std::abs(weight(i)) * tolerance(state, y[i]));
  return worst;
}

/// One interval's contribution to a law: its residual and its terms' magnitudes.
struct Step {
  double residual = 0.0, scale = 0.0;
  bool holds = true;  ///< false where the law has a term the signals do not record
  /// A trapezoid term, + or - the integral of f over [t_i, t_j].
  void Integral(double sign, double dt_s, double f_i, double f_j) {
    residual += sign * 0.5 * dt_s * (f_i + f_j);
    scale += 0.5 * dt_s * (std::abs(f_i) + std::abs(f_j));
  }
  /// A Stieltjes trapezoid term, + or - the integral of g dh over the interval.
  void Stieltjes(double sign, double g_i, double g_j, double h_i, double h_j) {
    const double area = 0.5 * (g_i + g_j) * (h_j - h_i);
    residual += sign * area;
    scale += std::abs(area);
  }
};

/// The law over the run from `step(i, j, dt_s, Step&)`, by pairs of intervals: the fine residual
/// and, from each pair's coarse trapezoid, the bound on its error. A lone last interval takes the
/// bound of the pair that ends with it.
template <class StepFn>
Balance Integrate(std::string name, std::span<const double> t_s, StepFn step) {
  Balance b{std::move(name)};
  const auto at = [&](std::size_t i, std::size_t j) {
    Step s;
    step(i, j, t_s[j] - t_s[i], s);
    return s;
  };
  const std::size_t n = t_s.size();
  for (std::size_t i = 0; i + 1 < n; i += 2) {
    const bool lone = i + 2 >= n;
    const std::size_t first = lone ? i - 1 : i;  // n >= 3 whenever the last interval is lone
    const Step a = at(first, first + 1), c = at(first + 1, first + 2), whole = at(first, first + 2);
    if (!(a.holds && c.holds && whole.holds)) {
      b.skipped_s += t_s[std::min(i + 2, n - 1)] - t_s[i];
      continue;
    }
    const double fine = lone ? c.residual : a.residual + c.residual;
    b.residual += fine;
    b.scale += lone ? c.scale : a.scale + c.scale;
    b.quadrature_bound += std::abs(whole.residual - (a.residual + c.residual));
  }
  return b;
}

/// Two-chamber plant (two_chamber_plant.h), per chamber, with c = 1 (no cavitation fade):
///   integral of (Q_PA - Q_AT - C_i (P1 - P2) - C_e P1) dt = A1 (x_end - x_0) + integral V1/beta
///   dP1 integral of (Q_PB - Q_BT + C_i (P1 - P2) - C_e P2) dt = -A2 (x_end - x_0) + integral
///   V2/beta dP2
/// with V1 = V01 + A1 (L/2 + x), V2 = V02 + A2 (L/2 - x). Both hold where c = 1: an interval with
/// a chamber's pressure in its cavitation band (below P_c + kCavitationBandPa) at an end holds for
/// neither that chamber's oil nor the energy (the fade turns oil into vapour the plant does not
/// record).
/// Energy, the valve's power into the chambers at their pressures (the same balances times P):
///   integral of (P1 q_1 + P2 q_2) dt = integral of (C_i (P1 - P2)^2 + C_e (P1^2 + P2^2)) dt
///       + integral of (A1 P1 - A2 P2) v dt + sum_i integral of V_i P_i / beta dP_i
/// where q_i is the chamber's valve flow; and the piston's power:
///   integral of (A1 P1 - A2 P2) v dt = m (v_end^2 - v_0^2) / 2 + k (x_end^2 - x_0^2) / 2
///       + integral of (F_f + F_ext - F_stop) v dt.
inline std::vector<Balance> TwoChamberBalances(const SignalLog& log, const TwoChamberParameters& p,
                                               const StateTolerance& tol) {
  using TC = TwoChamberPlant;
  const auto t = log.Column("t_s"), x = log.Column("position_m"), v = log.Column("velocity_m_s"),
             p1 = log.Column("cap_pressure_pa"), p2 = log.Column("rod_pressure_pa"),
             qpa = log.Column("q_pa_m3_s"), qat = log.Column("q_at_m3_s"),
             qpb = log.Column("q_pb_m3_s"), qbt = log.Column("q_bt_m3_s"),
             piston = log.Column("piston_force_n"), external = log.Column("external_force_n"),
             friction = log.Column("friction_force_n"), stop = log.Column("end_stop_force_n");
  const double ci = p.internal_leakage_m3_per_s_pa, ce = p.external_leakage_m3_per_s_pa;
  const double beta = p.bulk_modulus_pa;
  const double liquid_pa = p.cavitation_pressure_pa + TwoChamberPlant::kCavitationBandPa;
  const auto liquid = [&](std::span<const double> pressure, std::size_t i, std::size_t j) {
    return pressure[i] >= liquid_pa && pressure[j] >= liquid_pa;
  };
  const auto v1 = [&](std::size_t i) {
    return p.cap_dead_volume_m3 + p.cap_area_m2 * (p.half_stroke_m + x[i]);
  };
  const auto v2 = [&](std::size_t i) {
    return p.rod_dead_volume_m3 + p.rod_side_area_m2 * (p.half_stroke_m - x[i]);
  };
  const auto cap_in = [&](std::size_t i) {
    return qpa[i] - qat[i] - ci * (p1[i] - p2[i]) - ce * p1[i];
  };
  const auto rod_in = [&](std::size_t i) {
    return qpb[i] - qbt[i] + ci * (p1[i] - p2[i]) - ce * p2[i];
  };
  std::vector<Balance> out;
  out.push_back(Integrate("cap chamber oil (m^3)", t, [&](auto i, auto j, double dt, Step& s) {
    s.holds = liquid(p1, i, j);
    s.Integral(1.0, dt, cap_in(i), cap_in(j));
    s.Stieltjes(-1.0, p.cap_area_m2, p.cap_area_m2, x[i], x[j]);
    s.Stieltjes(-1.0, v1(i) / beta, v1(j) / beta, p1[i], p1[j]);
  }));
  out.push_back(Integrate("rod chamber oil (m^3)", t, [&](auto i, auto j, double dt, Step& s) {
    s.holds = liquid(p2, i, j);
    s.Integral(1.0, dt, rod_in(i), rod_in(j));
    s.Stieltjes(1.0, p.rod_side_area_m2, p.rod_side_area_m2, x[i], x[j]);
    s.Stieltjes(-1.0, v2(i) / beta, v2(j) / beta, p2[i], p2[j]);
  }));
  // A step's error in P_i is oil V_i / beta dP_i; in P_i and v, energy V_i P_i / beta dP_i, m v dv.
  out[0].step_error = StepError(tol, TC::kCapPressure, p1, [&](auto i) { return v1(i) / beta; });
  out[1].step_error = StepError(tol, TC::kRodPressure, p2, [&](auto i) { return v2(i) / beta; });
  const auto valve_w = [&](std::size_t i) {
    return p1[i] * (qpa[i] - qat[i]) + p2[i] * (qpb[i] - qbt[i]);
  };
  const auto leak_w = [&](std::size_t i) {
    const double dp = p1[i] - p2[i];
    return ci * dp * dp + ce * (p1[i] * p1[i] + p2[i] * p2[i]);
  };
  out.push_back(Integrate("hydraulic energy (J)", t, [&](auto i, auto j, double dt, Step& s) {
    s.holds = liquid(p1, i, j) && liquid(p2, i, j);
    s.Integral(1.0, dt, valve_w(i), valve_w(j));
    s.Integral(-1.0, dt, leak_w(i), leak_w(j));
    s.Integral(-1.0, dt, piston[i] * v[i], piston[j] * v[j]);
    s.Stieltjes(-1.0, v1(i) * p1[i] / beta, v1(j) * p1[j] / beta, p1[i], p1[j]);
    s.Stieltjes(-1.0, v2(i) * p2[i] / beta, v2(j) * p2[j] / beta, p2[i], p2[j]);
  }));
  out[2].step_error =
      StepError(tol, TC::kCapPressure, p1, [&](auto i) { return v1(i) * p1[i] / beta; }) +
      StepError(tol, TC::kRodPressure, p2, [&](auto i) { return v2(i) * p2[i] / beta; });
  const auto loss_w = [&](std::size_t i) { return (friction[i] + external[i] - stop[i]) * v[i]; };
  out.push_back(Integrate("mechanical energy (J)", t, [&](auto i, auto j, double dt, Step& s) {
    s.Integral(1.0, dt, piston[i] * v[i], piston[j] * v[j]);
    s.Stieltjes(-1.0, p.mass_kg * v[i], p.mass_kg * v[j], v[i], v[j]);
    s.Stieltjes(-1.0, p.spring_stiffness_n_per_m * x[i], p.spring_stiffness_n_per_m * x[j], x[i],
                x[j]);
    s.Integral(-1.0, dt, loss_w(i), loss_w(j));
  }));
  out[3].step_error = StepError(tol, TC::kVelocity, v, [&](auto i) { return p.mass_kg * v[i]; });
  return out;
}

/// The paper's load-pressure plant (load_pressure_plant.h):
///   integral of (Q_L - C_tm P_L) dt = A (x_end - x_0) + V_t / (4 beta) (P_L,end - P_L,0)
/// and the same times P_L, the energy the valve delivers to the load:
///   integral of (P_L Q_L - C_tm P_L^2) dt = integral of A P_L v dt + V_t / (8 beta) delta(P_L^2)
///   integral of A P_L v dt = m delta(v^2) / 2 + k delta(x^2) / 2 + integral of (F_f - F_stop) v dt
/// with F_f and F_stop the plant's own laws on the recorded x and v.
inline std::vector<Balance> LoadPressureBalances(const SignalLog& log, const PlantParameters& p,
                                                 const StateTolerance& tol) {
  const LoadPressurePlant plant(p);
  const auto t = log.Column("t_s"), x = log.Column("position_m"), v = log.Column("velocity_m_s"),
             pl = log.Column("load_pressure_pa"), ql = log.Column("load_flow_m3_s");
  const double ctm = p.leakage_m3_per_s_pa, a = p.piston_area_m2;
  const double compliance_m3_per_pa = p.total_volume_m3 / (4.0 * p.bulk_modulus_pa);
  const auto load_in = [&](std::size_t i) { return ql[i] - ctm * pl[i]; };
  std::vector<Balance> out;
  out.push_back(Integrate("load oil (m^3)", t, [&](auto i, auto j, double dt, Step& s) {
    s.Integral(1.0, dt, load_in(i), load_in(j));
    s.Stieltjes(-1.0, a, a, x[i], x[j]);
    s.Stieltjes(-1.0, compliance_m3_per_pa, compliance_m3_per_pa, pl[i], pl[j]);
  }));
  out[0].step_error = StepError(tol, kLoadPressure, pl, [&](auto) { return compliance_m3_per_pa; });
  const auto valve_w = [&](std::size_t i) { return pl[i] * load_in(i); };
  const auto piston_w = [&](std::size_t i) { return a * pl[i] * v[i]; };
  out.push_back(Integrate("hydraulic energy (J)", t, [&](auto i, auto j, double dt, Step& s) {
    s.Integral(1.0, dt, valve_w(i), valve_w(j));
    s.Integral(-1.0, dt, piston_w(i), piston_w(j));
    s.Stieltjes(-1.0, compliance_m3_per_pa * pl[i], compliance_m3_per_pa * pl[j], pl[i], pl[j]);
  }));
  out[1].step_error =
      StepError(tol, kLoadPressure, pl, [&](auto i) { return compliance_m3_per_pa * pl[i]; });
  const auto loss_w = [&](std::size_t i) {
    return (plant.FrictionForce(v[i]) - plant.EndStopForce(x[i], v[i])) * v[i];
  };
  out.push_back(Integrate("mechanical energy (J)", t, [&](auto i, auto j, double dt, Step& s) {
    s.Integral(1.0, dt, piston_w(i), piston_w(j));
    s.Stieltjes(-1.0, p.mass_kg * v[i], p.mass_kg * v[j], v[i], v[j]);
    s.Stieltjes(-1.0, p.spring_stiffness_n_per_m * x[i], p.spring_stiffness_n_per_m * x[j], x[i],
                x[j]);
    s.Integral(-1.0, dt, loss_w(i), loss_w(j));
  }));
  out[2].step_error = StepError(tol, kVelocity, v, [&](auto i) { return p.mass_kg * v[i]; });
  return out;
}

}  // namespace hydroservo::balances
