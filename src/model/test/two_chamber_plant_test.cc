#include "model/two_chamber_plant.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>
#include <boost/numeric/odeint.hpp>

#include "model/load_pressure_plant.h"
#include "model/plant_jacobian.h"
#include "model/two_chamber_derived.h"

namespace hydroservo {
namespace {

using ::testing::HasSubstr;
using TC = TwoChamberPlant;

// The paper's plant and the two-chamber plant built to be the same near mid-stroke (DESIGN.md
// section 2b): A1 = A2 = A, V01 = V02 = V_t/2 - A L/2, critical centre, P_t = 0, C_e = 0,
// C_i = C_tm. The paper's C_0 x_v sqrt(P_s - P_L) per edge: with C_d w taken over unchanged,
// C_d w sqrt(2/rho) r(d/2; p_cr/2) = C_d w / sqrt(rho) r(d; p_cr), so the edges' p_cr is half the
// paper's.
struct PaperPair {
  PlantParameters paper;
  TwoChamberParameters tc;
};

PaperPair SymmetricPair() {
  PaperPair pair;
  PlantParameters& pp = pair.paper;
  pp = ParameterSet("paper-5.2");
  pp.half_stroke_m = 0.05;  // V_t / A = 0.102 m: the paper's 200 mm stroke does not fit its V_t
  pp.viscous_friction_n_s_per_m = 30.0;
  pp.stribeck_excess_friction_n = 0.1;
  pp.spring_stiffness_n_per_m = 1e3;
  pair.tc = SymmetricTwoChamber(pp);
  return pair;
}

StateVector State(double x, double v, double cap_pa, double rod_pa, double spool_m,
                  double spool_v) {
  return {x, v, cap_pa, rod_pa, spool_m, spool_v, 0.0, 0.0};
}

TEST(TwoChamberPlant, SymmetricMidStrokePlantIsThePapersLoadPressurePlant) {
  const PaperPair pair = SymmetricPair();
  const TwoChamberPlant plant(pair.tc);
  const double ps = pair.paper.supply_pressure_pa;
  // Scales of the rates, for "equal to rounding".
  const double pressure_rate_scale =
      4 * pair.paper.bulk_modulus_pa / pair.paper.total_volume_m3 * 2.6e-5;
  const double acceleration_scale = pair.paper.piston_area_m2 * ps / pair.paper.mass_kg;
  int checked = 0;
  for (double load_pa : {-0.9 * ps, -2e6, -1e4, 0.0, 3e4, 1.5e6, 0.9 * ps}) {
    for (double v : {-0.1, -1e-4, 0.0, 2e-4, 0.08}) {
      for (double spool_m : {-2.3e-4, -1e-6, 0.0, 5e-7, 1.2e-4, 2.38e-4}) {
        for (double command_v : {-12.0, -3.0, 0.5, 10.0}) {
          const double spool_v = 1e-3;
          StateVector paper{};
          LoadPressurePlant(pair.paper)
              .Derivatives(0.0, {0.0, v, load_pa, spool_m, spool_v}, command_v, kSpoolFree, paper);
          StateVector dxdt{};
          plant.Derivatives(0.0,
                            State(0.0, v, (ps + load_pa) / 2, (ps - load_pa) / 2, spool_m, spool_v),
                            command_v, kSpoolFree, dxdt);
          const std::string at = "P_L " + std::to_string(load_pa) + " v " + std::to_string(v) +
                                 " x_v " + std::to_string(spool_m);
          EXPECT_NEAR(dxdt[TC::kPosition], paper[0], 0.0) << at;
          EXPECT_NEAR(dxdt[TC::kVelocity], paper[1], 1e-13 * acceleration_scale) << at;
          EXPECT_NEAR(dxdt[TC::kCapPressure] - dxdt[TC::kRodPressure], paper[2],
                      1e-13 * pressure_rate_scale)
              << at;
          // The symmetric flows keep P1 + P2 = P_s, the paper's implicit assumption.
          EXPECT_NEAR(dxdt[TC::kCapPressure] + dxdt[TC::kRodPressure], 0.0,
                      1e-13 * pressure_rate_scale)
              << at;
          EXPECT_NEAR(dxdt[TC::kSpoolPosition], paper[3], 0.0) << at;
          EXPECT_NEAR(dxdt[TC::kSpoolVelocity], paper[4], 1e-14 * std::abs(paper[4]) + 1e-18) << at;
          ++checked;
        }
      }
    }
  }
  EXPECT_EQ(checked, 7 * 5 * 6 * 4);
}

// Newton's method with the plant's AD Jacobian on the rows and columns `slots`, the other states
// held; a step is halved until the scaled residual falls.
template <int N>
StateVector SolveSteadyState(const TwoChamberPlant& plant, StateVector x, double command_v,
                             PlantMode mode, const std::array<int, N>& slots,
                             const std::array<double, N>& residual_scale) {
  const auto residual = [&](const StateVector& s) {
    StateVector dxdt{};
    plant.Derivatives(0.0, s, command_v, mode, dxdt);
    Eigen::Matrix<double, N, 1> r;
    for (int i = 0; i < N; ++i) r(i) = dxdt[slots[i]] / residual_scale[i];
    return r;
  };
  for (int iteration = 0; iteration < 100; ++iteration) {
    const Eigen::Matrix<double, N, 1> r = residual(x);
    if (r.norm() < 1e-14) break;
    const PlantJacobian j = plant.Linearize(0.0, x, command_v);
    Eigen::Matrix<double, N, N> jr;
    for (int a = 0; a < N; ++a)
      for (int b = 0; b < N; ++b) jr(a, b) = j.a(slots[a], slots[b]) / residual_scale[a];
    const Eigen::Matrix<double, N, 1> step = jr.fullPivLu().solve(-r);
    double share = 1.0;
    for (int halving = 0; halving < 40; ++halving, share /= 2) {
      StateVector trial = x;
      for (int i = 0; i < N; ++i) trial[slots[i]] += share * step(i);
      if (residual(trial).norm() < r.norm()) {
        x = trial;
        break;
      }
    }
  }
  return x;
}

// No friction, no leakage and a transition pressure far below the drops: the closed form's
// assumptions, to (p_cr / dp)^2 / 4 ~ 1e-7.
TwoChamberParameters IdealPress() {
  TwoChamberParameters p;
  p.coulomb_friction_n = 0.0;
  p.viscous_friction_n_s_per_m = 0.0;
  p.internal_leakage_m3_per_s_pa = 0.0;
  p.external_leakage_m3_per_s_pa = 0.0;
  p.transition_pressure_pa = 1e3;
  return p;
}

void ExpectFullOpeningSpeeds(const TwoChamberParameters& p) {
  const TwoChamberPlant plant(p);
  const double a1 = p.cap_area_m2;
  const double a2 = p.rod_side_area_m2;
  const double ps = p.supply_pressure_pa;
  const double pt = p.tank_pressure_pa;
  const double k = p.discharge_coefficient * p.area_gradient_m * std::sqrt(2 / p.density_kg_m3);
  const double open = p.max_spool_position_m;
  // Extending: A1 v = k a_PA sqrt(P_s - P1), A2 v = k a_BT sqrt(P2 - P_t), A1 P1 = A2 P2.
  const double a_pa = open + p.lap_pa_m;
  const double a_bt = open + p.lap_bt_m;
  const double extend = k * std::sqrt((a1 * ps - a2 * pt) / (std::pow(a1, 3) / (a_pa * a_pa) +
                                                             std::pow(a2, 3) / (a_bt * a_bt)));
  const double a_pb = open + p.lap_pb_m;
  const double a_at = open + p.lap_at_m;
  const double retract = k * std::sqrt((a2 * ps - a1 * pt) / (std::pow(a2, 3) / (a_pb * a_pb) +
                                                              std::pow(a1, 3) / (a_at * a_at)));
  const std::array<int, 3> slots{TC::kVelocity, TC::kCapPressure, TC::kRodPressure};
  const std::array<double, 3> scale{a1 * ps / p.mass_kg, p.bulk_modulus_pa * 0.2,
                                    p.bulk_modulus_pa * 0.2};
  StateVector out = State(0.0, 0.1, 0.5 * ps, 0.3 * ps, open, 0.0);
  out = SolveSteadyState<3>(plant, out, 10.0, kSpoolAtPositiveStop, slots, scale);
  EXPECT_NEAR(out[TC::kVelocity] / extend, 1.0, 1e-6);
  // The closed form's pressures: P1 = P_s - (A1 v / k a_PA)^2.
  EXPECT_NEAR(out[TC::kCapPressure], ps - std::pow(a1 * extend / (k * a_pa), 2), 1e-6 * ps);
  EXPECT_NEAR(out[TC::kRodPressure], pt + std::pow(a2 * extend / (k * a_bt), 2), 1e-6 * ps);
  StateVector in = State(0.0, -0.1, 0.3 * ps, 0.5 * ps, -open, 0.0);
  in = SolveSteadyState<3>(plant, in, -10.0, kSpoolAtNegativeStop, slots, scale);
  EXPECT_NEAR(-in[TC::kVelocity] / retract, 1.0, 1e-6);

  const TwoChamberDerived d = DeriveTwoChamber(p);
  EXPECT_NEAR(d.extend_speed_m_s / extend, 1.0, 1e-12);
  EXPECT_NEAR(d.retract_speed_m_s / retract, 1.0, 1e-12);
}

TEST(TwoChamberPlant, SteadySpeedsAtFullOpeningMatchTheClosedForm) {
  TwoChamberParameters p = IdealPress();
  {
    SCOPED_TRACE("default press");
    ExpectFullOpeningSpeeds(p);
  }
  // The brief's form for equal openings and P_t = 0, v = C_d w x_v sqrt(2/rho) sqrt(A1 P_s /
  // (A1^3 + A2^3)): 0.1994 m/s for the default press.
  const double k = p.discharge_coefficient * p.area_gradient_m * std::sqrt(2 / p.density_kg_m3);
  const double a1 = p.cap_area_m2;
  const double a2 = p.rod_side_area_m2;
  EXPECT_NEAR(DeriveTwoChamber(p).extend_speed_m_s,
              k * p.max_spool_position_m *
                  std::sqrt(a1 * p.supply_pressure_pa / (std::pow(a1, 3) + std::pow(a2, 3))),
              1e-15);
  {
    SCOPED_TRACE("uneven laps, a tank pressure");
    p.lap_pa_m = 8e-5;
    p.lap_bt_m = -6e-5;
    p.lap_pb_m = -3e-5;
    p.lap_at_m = 1e-4;
    p.tank_pressure_pa = 3e5;
    ExpectFullOpeningSpeeds(p);
  }
}

TEST(TwoChamberPlant, BlockedSymmetricUnderlapSettlesAtHalfSupply) {
  for (double tank_pa : {0.0, 4e5}) {
    TwoChamberParameters p = IdealPress();
    p.tank_pressure_pa = tank_pa;
    p.lap_pa_m = p.lap_at_m = p.lap_pb_m = p.lap_bt_m = 1e-4;
    // r(P_s - P) = r(P - P_t) at P = (P_s + P_t) / 2, regularization and all.
    const double half_pa = (p.supply_pressure_pa + tank_pa) / 2;
    const BlockedChambers b = SolveBlockedChambers(p, 0.0);
    EXPECT_NEAR(b.cap_pressure_pa, half_pa, 1e-9 * p.supply_pressure_pa);
    EXPECT_NEAR(b.rod_pressure_pa, half_pa, 1e-9 * p.supply_pressure_pa);
    // And the plant itself rests there.
    const TwoChamberPlant plant(p);
    StateVector dxdt{};
    plant.Derivatives(0.0, State(0.0, 0.0, half_pa, half_pa, 0.0, 0.0), 0.0, kSpoolFree, dxdt);
    EXPECT_NEAR(dxdt[TC::kCapPressure], 0.0, 1e-6);
    EXPECT_NEAR(dxdt[TC::kRodPressure], 0.0, 1e-6);
    // Null leakage of the underlapped pairs: 2 C_d w u sqrt(2 (P_s - P) / rho).
    const double expected = 2 * p.discharge_coefficient * p.area_gradient_m * 1e-4 *
                            std::sqrt(2 * (p.supply_pressure_pa - half_pa) / p.density_kg_m3);
    EXPECT_NEAR(NullLeakageFlow(p) / expected, 1.0, 1e-7);
    std::array<double, 7> y{};
    {
      const StateVector xo = State(0.0, 0.0, half_pa, half_pa, 0.0, 0.0);
      for (int j = 0; j < 7; ++j) y[j] = plant.Output(j, 0.0, xo, kSpoolFree);
    }
    EXPECT_NEAR((y[TC::kFlowPA] + y[TC::kFlowPB]) / expected, 1.0, 1e-7);
  }
  // A critical centre passes nothing at null.
  EXPECT_EQ(NullLeakageFlow(IdealPress()), 0.0);
}

TEST(TwoChamberPlant, BlockedPressuresWithLeakageAgreeWithNewtonOnTheRightHandSide) {
  TwoChamberParameters p;  // the default press, regularized orifice and all
  p.internal_leakage_m3_per_s_pa = 2e-11;
  p.external_leakage_m3_per_s_pa = 3e-12;
  p.tank_pressure_pa = 1e5;
  p.lap_pa_m = 1e-4;
  p.lap_at_m = 5e-5;
  p.lap_pb_m = 8e-5;
  p.lap_bt_m = 1.2e-4;
  const TwoChamberPlant plant(p);
  const std::array<int, 2> slots{TC::kCapPressure, TC::kRodPressure};
  const std::array<double, 2> scale{1e9, 1e9};
  for (double spool_m : {0.0, 2e-5, -7e-5, p.max_spool_position_m, -p.max_spool_position_m}) {
    const BlockedChambers b = SolveBlockedChambers(p, spool_m);
    StateVector x =
        State(0.0, 0.0, 0.4 * p.supply_pressure_pa, 0.6 * p.supply_pressure_pa, spool_m, 0.0);
    x = SolveSteadyState<2>(plant, x, 0.0, kSpoolFree, slots, scale);
    EXPECT_NEAR(b.cap_pressure_pa, x[TC::kCapPressure], 1e-9 * p.supply_pressure_pa) << spool_m;
    EXPECT_NEAR(b.rod_pressure_pa, x[TC::kRodPressure], 1e-9 * p.supply_pressure_pa) << spool_m;
    EXPECT_NEAR(b.piston_force_n,
                p.cap_area_m2 * x[TC::kCapPressure] - p.rod_side_area_m2 * x[TC::kRodPressure],
                1e-9 * p.supply_pressure_pa * p.cap_area_m2);
  }
  // Leakage keeps a fully open, blocked cap chamber below P_s and the rod chamber above P_t.
  const BlockedChambers open = SolveBlockedChambers(p, p.max_spool_position_m);
  EXPECT_LT(open.cap_pressure_pa, p.supply_pressure_pa);
  EXPECT_GT(open.rod_pressure_pa, p.tank_pressure_pa);
  EXPECT_LT(open.piston_force_n, DeriveTwoChamber(p).extend_stall_force_n);
}

TEST(TwoChamberPlant, BlockedWithoutLeakageReachesTheStallForces) {
  const TwoChamberParameters p = IdealPress();
  const TwoChamberDerived d = DeriveTwoChamber(p);
  const BlockedChambers out = SolveBlockedChambers(p, p.max_spool_position_m);
  EXPECT_DOUBLE_EQ(out.cap_pressure_pa, p.supply_pressure_pa);
  EXPECT_DOUBLE_EQ(out.rod_pressure_pa, p.tank_pressure_pa);
  EXPECT_NEAR(out.piston_force_n, p.cap_area_m2 * p.supply_pressure_pa, 1e-9);
  EXPECT_NEAR(d.extend_stall_force_n, p.cap_area_m2 * p.supply_pressure_pa, 1e-9);
  const BlockedChambers in = SolveBlockedChambers(p, -p.max_spool_position_m);
  EXPECT_NEAR(-in.piston_force_n, p.rod_side_area_m2 * p.supply_pressure_pa, 1e-9);
  EXPECT_NEAR(d.retract_stall_force_n, p.rod_side_area_m2 * p.supply_pressure_pa, 1e-9);
  // A centred critical-centre spool with no leakage seals both chambers: refused, not guessed.
  EXPECT_THROW(SolveBlockedChambers(p, 0.0), std::invalid_argument);
  EXPECT_THROW(SolveBlockedChambers(p, 2 * p.max_spool_position_m), std::invalid_argument);
}

TEST(TwoChamberDerived, HydraulicFrequencyIsTheBlockedPlantsEigenvalue) {
  // Blocked valve, no leakage, no friction: (v, P1, P2) oscillate at w_h(x), eigenvalues +-i w_h.
  TwoChamberParameters p = IdealPress();
  const TwoChamberPlant plant(p);
  for (double x : {-0.09, -0.03, 0.0, 0.05, 0.095}) {
    const PlantJacobian j = plant.Linearize(0.0, State(x, 0.0, 3e6, 4e6, 0.0, 0.0), 0.0);
    const Eigen::Matrix3d block = j.a.block(1, 1, 3, 3);
    const auto eigenvalues = block.eigenvalues();
    double largest = 0.0;
    for (int i = 0; i < 3; ++i) largest = std::max(largest, std::abs(eigenvalues(i).imag()));
    EXPECT_NEAR(HydraulicFrequencyRadS(p, x) / largest, 1.0, 1e-12) << x;
  }
  // The minimum over the stroke against a scan of 20001 positions.
  for (double rod_dead_m3 : {5e-5, 1e-6, 4e-4}) {
    p.rod_dead_volume_m3 = rod_dead_m3;
    const TwoChamberDerived d = DeriveTwoChamber(p);
    double best = std::numeric_limits<double>::infinity();
    double best_x = 0.0;
    for (int i = 0; i <= 20000; ++i) {
      const double x = -p.half_stroke_m + 2 * p.half_stroke_m * i / 20000.0;
      if (HydraulicFrequencyRadS(p, x) < best) {
        best = HydraulicFrequencyRadS(p, x);
        best_x = x;
      }
    }
    EXPECT_LE(d.min_frequency_rad_s, best * (1 + 1e-14)) << rod_dead_m3;
    EXPECT_NEAR(d.min_frequency_rad_s / best, 1.0, 1e-8) << rod_dead_m3;
    EXPECT_NEAR(d.min_frequency_position_m, best_x, 2 * p.half_stroke_m / 20000) << rod_dead_m3;
    EXPECT_NEAR(d.mid_stroke_frequency_rad_s, HydraulicFrequencyRadS(p, 0.0), 0.0);
  }
}

// The AD Jacobian against central differences, every entry, at states that exercise each term:
// all four edges open, seal friction, a penetrated workpiece and end stop, a chamber in the
// cavitation band.
TEST(TwoChamberPlant, AutoDiffJacobianMatchesCentralDifferences) {
  TwoChamberParameters p;
  p.lap_pa_m = 1e-4;
  p.lap_at_m = 2e-4;
  p.lap_pb_m = 1.5e-4;
  p.lap_bt_m = 1.2e-4;
  p.seal_friction_n_per_pa = 2e-5;
  p.stribeck_excess_friction_n = 20.0;
  p.spring_stiffness_n_per_m = 3e4;
  p.external_leakage_m3_per_s_pa = 1e-12;
  ExternalForce workpiece;
  workpiece.kind = ExternalForceKind::kWorkpiece;
  workpiece.workpiece_position_m = 0.05;
  workpiece.workpiece_stiffness_n_per_m = 5e6;
  workpiece.workpiece_damping_n_s_per_m2 = 2e7;
  const TwoChamberPlant plant(p, workpiece);
  const std::array<double, 6> scale{0.1, 0.2, 1e7, 1e7, 5e-4, 5e-2};
  const std::array<StateVector, 4> states{
      State(0.01, 0.05, 4e6, 2.5e6, 5e-5, 1e-3),
      State(0.052, 0.003, 8e6, 1e6, 1.4e-4, -2e-2),    // pressing the workpiece
      State(-0.1002, -0.01, 1.2e6, 6e6, -8e-5, 1e-2),  // in the end stop
      State(-0.02, 0.15, 6e6, -7e4, 4e-4, 0.0),        // rod side cavitating
  };
  for (const StateVector& x : states) {
    for (double command_v : {3.0, -7.0, 14.0}) {  // 14 V: saturated
      const PlantJacobian j = plant.Linearize(0.0, x, command_v);
      StateVector f0{};
      plant.Derivatives(0.0, x, command_v, kSpoolFree, f0);
      for (int c = 0; c <= 6; ++c) {
        const double h = 1e-6 * (c < 6 ? scale[c] : 1.0);
        StateVector up = x, down = x;
        double u_up = command_v, u_down = command_v;
        if (c < 6) {
          up[c] += h;
          down[c] -= h;
        } else {
          u_up += h;
          u_down -= h;
        }
        StateVector f_up{}, f_down{};
        plant.Derivatives(0.0, up, u_up, kSpoolFree, f_up);
        plant.Derivatives(0.0, down, u_down, kSpoolFree, f_down);
        for (int r = 0; r < 6; ++r) {
          const double fd = (f_up[r] - f_down[r]) / (2 * h);
          const double ad = c < 6 ? j.a(r, c) : j.b(r);
          // Relative 1e-6 of the entry, or of the row's scale over the column's for entries
          // near zero.
          const double row_scale = (std::abs(f0[r]) + 1e-6 * scale[r] * 1e3) / scale[r];
          const double floor = 1e-7 * row_scale * scale[r] / (c < 6 ? scale[c] : 1.0);
          EXPECT_NEAR(ad, fd, 1e-6 * std::abs(fd) + floor)
              << "row " << r << " column " << c << " at x = " << x[0] << ", u = " << command_v;
        }
      }
    }
  }
}

// DESIGN.md 2b's equations written out again, term by term, off mid-stroke (where the paper test
// cannot look): volumes, all four edges open, both leakages, tank pressure, seal friction, spring,
// workpiece, in a state away from the end stops and the cavitation band.
TEST(TwoChamberPlant, RightHandSideIsDesignSection2bOffMidStroke) {
  TwoChamberParameters p;
  p.lap_pa_m = 1e-4;
  p.lap_at_m = 2e-4;
  p.lap_pb_m = 1.5e-4;
  p.lap_bt_m = 1.2e-4;
  p.internal_leakage_m3_per_s_pa = 3e-12;
  p.external_leakage_m3_per_s_pa = 1e-12;
  p.tank_pressure_pa = 2e5;
  p.seal_friction_n_per_pa = 2e-5;
  p.stribeck_excess_friction_n = 20.0;
  p.spring_stiffness_n_per_m = 3e4;
  ExternalForce workpiece;
  workpiece.kind = ExternalForceKind::kWorkpiece;
  workpiece.workpiece_position_m = 0.05;
  workpiece.workpiece_stiffness_n_per_m = 5e6;
  workpiece.workpiece_damping_n_s_per_m2 = 2e7;
  const TwoChamberPlant plant(p, workpiece);
  const double x = 0.0512, v = 0.004, p1 = 7.5e6, p2 = 1.3e6, xv = 6e-5, xv_dot = 1e-3;
  const double u = 4.0;
  StateVector dxdt{};
  plant.Derivatives(0.0, State(x, v, p1, p2, xv, xv_dot), u, kSpoolFree, dxdt);

  const auto root = [&](double dp) {
    return dp / std::pow(dp * dp + std::pow(p.transition_pressure_pa, 2), 0.25);
  };
  const double k = p.discharge_coefficient * p.area_gradient_m * std::sqrt(2 / p.density_kg_m3);
  const double q_pa = k * std::max(0.0, xv + p.lap_pa_m) * root(p.supply_pressure_pa - p1);
  const double q_at = k * std::max(0.0, -xv + p.lap_at_m) * root(p1 - p.tank_pressure_pa);
  const double q_pb = k * std::max(0.0, -xv + p.lap_pb_m) * root(p.supply_pressure_pa - p2);
  const double q_bt = k * std::max(0.0, xv + p.lap_bt_m) * root(p2 - p.tank_pressure_pa);
  ASSERT_GT(q_at, 0.0);  // all four edges pass oil here
  ASSERT_GT(q_pb, 0.0);
  const double v1 = p.cap_dead_volume_m3 + p.cap_area_m2 * (p.half_stroke_m + x);
  const double v2 = p.rod_dead_volume_m3 + p.rod_side_area_m2 * (p.half_stroke_m - x);
  const double ci = p.internal_leakage_m3_per_s_pa * (p1 - p2);
  const double p1_dot =
      p.bulk_modulus_pa / v1 *
      (q_pa - q_at - p.cap_area_m2 * v - ci - p.external_leakage_m3_per_s_pa * p1);
  const double p2_dot =
      p.bulk_modulus_pa / v2 *
      (q_pb - q_bt + p.rod_side_area_m2 * v + ci - p.external_leakage_m3_per_s_pa * p2);
  const double coulomb = p.coulomb_friction_n +
                         p.stribeck_excess_friction_n * std::exp(-std::pow(v / 0.01, 2)) +
                         p.seal_friction_n_per_pa * (p1 + p2);
  const double friction =
      coulomb * std::tanh(v / p.friction_velocity_scale_m_s) + p.viscous_friction_n_s_per_m * v;
  const double depth = x - 0.05;
  const double f_ext = depth * (5e6 + 2e7 * v);
  const double v_dot = (p.cap_area_m2 * p1 - p.rod_side_area_m2 * p2 - friction -
                        p.spring_stiffness_n_per_m * x - f_ext) /
                       p.mass_kg;
  const double we = p.valve_natural_frequency_rad_s;
  const double xv_ddot =
      we * we * (p.spool_gain_m_per_v() * u - xv) - 2 * p.valve_damping_ratio * we * xv_dot;
  EXPECT_EQ(dxdt[TC::kPosition], v);
  EXPECT_NEAR(dxdt[TC::kVelocity], v_dot, 1e-12 * std::abs(v_dot));
  EXPECT_NEAR(dxdt[TC::kCapPressure], p1_dot, 1e-11 * std::abs(p1_dot));
  EXPECT_NEAR(dxdt[TC::kRodPressure], p2_dot, 1e-11 * std::abs(p2_dot));
  EXPECT_EQ(dxdt[TC::kSpoolPosition], xv_dot);
  EXPECT_NEAR(dxdt[TC::kSpoolVelocity], xv_ddot, 1e-12 * std::abs(xv_ddot));
  // The outputs' flows are the same edges, their friction and stop the same forces.
  std::array<double, 9> y{};
  {
    const StateVector xo = State(x, v, p1, p2, xv, xv_dot);
    for (int j = 0; j < 9; ++j) y[j] = plant.Output(j, 0.0, xo, kSpoolFree);
  }
  EXPECT_NEAR(y[TC::kFlowPA], q_pa, 1e-12 * q_pa);
  EXPECT_NEAR(y[TC::kFlowAT], q_at, 1e-12 * q_at);
  EXPECT_NEAR(y[TC::kFlowPB], q_pb, 1e-12 * q_pb);
  EXPECT_NEAR(y[TC::kFlowBT], q_bt, 1e-12 * q_bt);
  EXPECT_NEAR(y[TC::kExternalForceOutput], f_ext, 1e-12 * f_ext);
  EXPECT_NEAR(y[TC::kFrictionForce], friction, 1e-12 * friction);
  EXPECT_EQ(y[TC::kEndStopForce], 0.0);
  // Beyond the stop at +L/2 the contact pushes back, delta (k + lambda v).
  const double over_m = 1e-5;
  const StateVector beyond = State(p.half_stroke_m + over_m, v, p1, p2, xv, xv_dot);
  EXPECT_NEAR(plant.Output(TC::kEndStopForce, 0.0, beyond, kSpoolFree),
              -over_m * (p.end_stop_stiffness_n_per_m + p.end_stop_damping_n_s_per_m2 * v), 1e-9);
}

TEST(TwoChamberPlant, SpoolStopCapturesAndReleasesAsThePaperPlant) {
  const TwoChamberParameters p;
  const TwoChamberPlant plant(p);
  const double stop = p.max_spool_position_m;
  ASSERT_EQ(plant.witnesses(kSpoolFree).size(), 1u);
  // Free: the clearance x_v,max - |x_v| and its rate -sgn(x_v) x_v'.
  StateVector x = State(0.0, 0.0, 5e6, 3e6, 0.9 * stop, 0.02);
  EXPECT_NEAR(plant.WitnessValue(0, x, 10.0, kSpoolFree), 0.1 * stop, 1e-18);
  EXPECT_EQ(plant.WitnessRate(0, x, kSpoolFree), -0.02);
  x[TC::kSpoolPosition] = stop * (1 + 1e-9);
  EXPECT_LE(plant.WitnessValue(0, x, 10.0, kSpoolFree), 0.0);
  // Capture: onto the stop, at rest, held.
  const PlantMode held = plant.Reset(0, x, kSpoolFree);
  EXPECT_EQ(held, kSpoolAtPositiveStop);
  EXPECT_EQ(x[TC::kSpoolPosition], stop);
  EXPECT_EQ(x[TC::kSpoolVelocity], 0.0);
  // Held: the spool does not move and the flow sees the stop even if the state drifts.
  StateVector dxdt{};
  StateVector drifted = x;
  drifted[TC::kSpoolPosition] = 0.5 * stop;
  plant.Derivatives(0.0, drifted, 10.0, held, dxdt);
  EXPECT_EQ(dxdt[TC::kSpoolPosition], 0.0);
  EXPECT_EQ(dxdt[TC::kSpoolVelocity], 0.0);
  StateVector at_stop{};
  plant.Derivatives(0.0, x, 10.0, kSpoolFree, at_stop);
  EXPECT_EQ(dxdt[TC::kCapPressure], at_stop[TC::kCapPressure]);
  // Release: held while k_u u >= x_v,max, released the moment the command pulls inward.
  EXPECT_GE(plant.WitnessValue(0, x, 10.0, held), 0.0);
  EXPECT_GE(plant.WitnessValue(0, x, 14.0, held), 0.0);  // saturated at 10 V
  EXPECT_NEAR(plant.WitnessValue(0, x, 9.0, held), p.spool_gain_m_per_v() * 9.0 - stop, 1e-18);
  EXPECT_LT(plant.WitnessValue(0, x, 9.0, held), 0.0);
  EXPECT_EQ(plant.Reset(0, x, held), kSpoolFree);
  // The negative stop, and a state that starts beyond it.
  StateVector beyond = State(0.0, 0.0, 1e6, 1e6, -1.5 * stop, -0.1);
  EXPECT_EQ(plant.InitialMode(beyond), kSpoolAtNegativeStop);
  EXPECT_EQ(beyond[TC::kSpoolPosition], -stop);
  EXPECT_EQ(beyond[TC::kSpoolVelocity], 0.0);
  EXPECT_NEAR(plant.WitnessValue(0, beyond, -9.0, kSpoolAtNegativeStop),
              -stop + p.spool_gain_m_per_v() * 9.0, 1e-18);
}

TEST(TwoChamberPlant, CommandShiftEqualsAFreshEvaluation) {
  const TwoChamberPlant plant{TwoChamberParameters{}};
  const StateVector x = State(0.01, 0.05, 4e6, 2.5e6, 1e-4, 1e-3);
  for (PlantMode mode : {kSpoolFree, kSpoolAtPositiveStop}) {
    StateVector shifted{}, fresh{};
    plant.Derivatives(0.0, x, 2.0, mode, shifted);
    plant.ShiftDerivativeForCommand(shifted, 2.0, -13.0, mode);
    plant.Derivatives(0.0, x, -13.0, mode, fresh);
    for (int i = 0; i < TC::kStateCount; ++i)
      EXPECT_NEAR(shifted[i], fresh[i], 1e-12 * (std::abs(fresh[i]) + 1.0)) << i;
  }
}

// A fast retraction against a closed supply edge: the spool held fully open to extend (P-B
// closed), an 18 kN load driving the piston back faster than the tank can refill the growing rod
// chamber through B-T. The rod pressure must sit on the floor, never below, with a sane step count.
TEST(TwoChamberPlant, CavitationFloorHoldsInAFastRetraction) {
  TwoChamberParameters p;
  ExternalForce load;
  load.kind = ExternalForceKind::kConstant;
  load.force_n = 18e3;
  const TwoChamberPlant plant(p, load);
  const std::array<double, 6> scale{0.1, 0.2, 1e7, 1e7, 5e-4, 5e-2};
  using Scaled = std::array<double, 6>;
  const auto rhs = [&](const Scaled& y, Scaled& dydt, double t) {
    StateVector x{}, dxdt{};
    for (int i = 0; i < 6; ++i) x[i] = y[i] * scale[i];
    plant.Derivatives(t, x, 10.0, kSpoolAtPositiveStop, dxdt);
    for (int i = 0; i < 6; ++i) dydt[i] = dxdt[i] / scale[i];
  };
  Scaled y{0.05 / scale[0],
           0.0,
           p.supply_pressure_pa / scale[2],
           0.0,
           p.max_spool_position_m / scale[4],
           0.0};
  double lowest_rod_pa = std::numeric_limits<double>::infinity();
  double lowest_velocity = 0.0;
  long observations = 0;
  namespace odeint = boost::numeric::odeint;
  const std::size_t steps = odeint::integrate_adaptive(
      odeint::make_controlled(1e-6, 1e-6, odeint::runge_kutta_dopri5<Scaled>()), rhs, y, 0.0, 0.2,
      1e-6, [&](const Scaled& s, double) {
        lowest_rod_pa = std::min(lowest_rod_pa, s[TC::kRodPressure] * scale[3]);
        lowest_velocity = std::min(lowest_velocity, s[TC::kVelocity] * scale[1]);
        ++observations;
      });
  const double floor_pa = p.cavitation_pressure_pa;
  EXPECT_GE(lowest_rod_pa, floor_pa - 1.0);  // within the pressure's 10 Pa noise level
  // It did cavitate: the rod pressure ends on the floor's band, the piston retracting.
  EXPECT_LT(y[TC::kRodPressure] * scale[3], floor_pa + TwoChamberPlant::kCavitationBandPa);
  EXPECT_LT(lowest_velocity, -0.1);
  EXPECT_LT(y[TC::kVelocity] * scale[1], -0.1);
  EXPECT_LT(steps, 20000u) << "step-size collapse on the floor";
  StateVector end{};
  for (int i = 0; i < 6; ++i) end[i] = y[i] * scale[i];
  EXPECT_FALSE(plant.CheckState(end).has_value());
  RecordProperty("steps", static_cast<int>(steps));
  RecordProperty("lowest_rod_pressure_pa", std::to_string(lowest_rod_pa));
}

// An integrator's step that crossed the floor is pulled back: below P_c the fade is odd, so a
// draining chamber's pressure rate there is the mirror of the rate as far above the floor. With
// the rate zeroed below the floor, dopri5 left random press 25431's cap chamber 10 kPa under it
// (an error its estimate saw as 30 Pa). The rate is continuous through the floor.
TEST(TwoChamberPlant, ACrossingOfTheCavitationFloorIsPulledBack) {
  const TwoChamberParameters p;
  const TwoChamberPlant plant(p);
  const auto rod_rate_pa_s = [&](double s) {  // s: (P2 - P_c) / kCavitationBandPa
    StateVector x{}, dxdt{};
    x[TC::kPosition] = 0.05;
    x[TC::kVelocity] = -0.5;  // retracting: the rod chamber grows and drains
    x[TC::kCapPressure] = 0.5 * p.supply_pressure_pa;
    x[TC::kRodPressure] = p.cavitation_pressure_pa + s * TwoChamberPlant::kCavitationBandPa;
    plant.Derivatives(0.0, x, 0.0, kSpoolFree, dxdt);
    return dxdt[TC::kRodPressure];
  };
  const double unfaded_pa_s = rod_rate_pa_s(1.0);
  ASSERT_LT(unfaded_pa_s, 0.0);
  for (double s : {0.25, 0.5, 0.75, 1.0, 2.0}) {
    EXPECT_LT(rod_rate_pa_s(s), 0.0) << s;
    // c(-s) = -c(s) times the same net drain (the flow barely depends on 50 kPa at P_s/2).
    EXPECT_NEAR(rod_rate_pa_s(-s), -rod_rate_pa_s(std::min(s, 1.0)), 1e-3 * -unfaded_pa_s) << s;
  }
  EXPECT_NEAR(rod_rate_pa_s(1e-4), 0.0, 1e-6 * -unfaded_pa_s);
  EXPECT_NEAR(rod_rate_pa_s(-1e-4), 0.0, 1e-6 * -unfaded_pa_s);
}

TEST(TwoChamberPlant, DeclaresItsStatesOutputsAndKind) {
  const TwoChamberParameters p;
  const TwoChamberPlant plant(p);
  EXPECT_EQ(plant.kind(), "two_chamber");
  const std::array<std::string_view, 6> names{"position_m",       "velocity_m_s",
                                              "cap_pressure_pa",  "rod_pressure_pa",
                                              "spool_position_m", "spool_velocity_m_s"};
  ASSERT_EQ(plant.states().size(), names.size());
  for (std::size_t i = 0; i < names.size(); ++i) {
    EXPECT_EQ(plant.states()[i].name, names[i]);
    EXPECT_EQ(plant.StateIndex(names[i]), static_cast<int>(i));
  }
  EXPECT_DOUBLE_EQ(plant.states()[TC::kCapPressure].default_absolute_tolerance,
                   1e-6 * p.supply_pressure_pa);
  EXPECT_DOUBLE_EQ(plant.states()[TC::kPosition].default_absolute_tolerance,
                   1e-6 * p.half_stroke_m);
  // Outputs: the piston force A1 P1 - A2 P2, the external force, P1 - P2, ..., friction, stops.
  ExternalForce f;
  f.kind = ExternalForceKind::kConstant;
  f.force_n = 1234.0;
  const TwoChamberPlant loaded(p, f);
  ASSERT_EQ(loaded.outputs().size(), 9u);
  EXPECT_EQ(loaded.outputs()[TC::kPistonForce].name, "piston_force_n");
  EXPECT_EQ(loaded.outputs()[TC::kExternalForceOutput].name, "external_force_n");
  EXPECT_EQ(loaded.outputs()[TC::kLoadPressure].name, "load_pressure_pa");
  EXPECT_EQ(loaded.outputs()[TC::kFrictionForce].name, "friction_force_n");
  EXPECT_EQ(loaded.outputs()[TC::kEndStopForce].name, "end_stop_force_n");
  std::array<double, 9> y{};
  {
    const StateVector xo = State(0.0, 0.0, 6e6, 2e6, 0.0, 0.0);
    for (int j = 0; j < 9; ++j) y[j] = loaded.Output(j, 0.0, xo, kSpoolFree);
  }
  EXPECT_NEAR(y[TC::kPistonForce], p.cap_area_m2 * 6e6 - p.rod_side_area_m2 * 2e6, 1e-9);
  EXPECT_EQ(y[TC::kExternalForceOutput], 1234.0);
  EXPECT_EQ(y[TC::kLoadPressure], 4e6);
  // Positive F_ext opposes extension.
  StateVector free_rate{}, loaded_rate{};
  const StateVector x = State(0.0, 0.0, 6e6, 2e6, 0.0, 0.0);
  plant.Derivatives(0.0, x, 0.0, kSpoolFree, free_rate);
  loaded.Derivatives(0.0, x, 0.0, kSpoolFree, loaded_rate);
  EXPECT_NEAR(loaded_rate[TC::kVelocity] - free_rate[TC::kVelocity], -1234.0 / p.mass_kg, 1e-9);
}

TEST(TwoChamberPlant, SealFrictionFollowsTheStatedLaw) {
  TwoChamberParameters p;
  p.seal_friction_n_per_pa = 1e-5;
  p.viscous_friction_n_s_per_m = 0.0;
  const TwoChamberPlant with(p);
  p.seal_friction_n_per_pa = 0.0;
  const TwoChamberPlant without(p);
  const double v = 2e-3;
  for (double rod_pa : {-5e4, 3e6}) {
    const StateVector x = State(0.0, v, 6e6, rod_pa, 0.0, 0.0);
    StateVector a{}, b{};
    with.Derivatives(0.0, x, 0.0, kSpoolFree, a);
    without.Derivatives(0.0, x, 0.0, kSpoolFree, b);
    const double loaded_pa = 6e6 + std::max(rod_pa, 0.0);
    const double expected_n = 1e-5 * loaded_pa * std::tanh(v / p.friction_velocity_scale_m_s);
    EXPECT_NEAR((b[TC::kVelocity] - a[TC::kVelocity]) * p.mass_kg, expected_n, 1e-9);
  }
}

TEST(TwoChamberPlant, CheckStateFlagsPressuresFarOutsideTheirBounds) {
  const TwoChamberParameters p;
  const TwoChamberPlant plant(p);
  EXPECT_FALSE(plant.CheckState(State(0.0, 0.0, 5e6, 1e6, 0.0, 0.0)).has_value());
  const auto low = plant.CheckState(State(0.0, 0.0, 5e6, -2e6, 0.0, 0.0));
  ASSERT_TRUE(low.has_value());
  EXPECT_THAT(low->what, HasSubstr("rod_pressure_pa"));
  EXPECT_FALSE(low->hint.empty());
  const auto high = plant.CheckState(State(0.0, 0.0, 2.1 * p.supply_pressure_pa, 0, 0, 0));
  ASSERT_TRUE(high.has_value());
  EXPECT_THAT(high->what, HasSubstr("cap_pressure_pa"));
  const auto through = plant.CheckState(State(0.2, 0.0, 5e6, 1e6, 0.0, 0.0));
  ASSERT_TRUE(through.has_value());
  EXPECT_THAT(through->what, HasSubstr("position_m"));
}

TEST(ExternalForce, TableInterpolatesLinearlyAndHoldsBeyondItsEnds) {
  ExternalForce f;
  f.kind = ExternalForceKind::kTable;
  f.times_s = {0.1, 0.3, 0.4};
  f.forces_n = {100.0, 500.0, -200.0};
  EXPECT_EQ(f.Force(0.0, 0.0, 0.0), 100.0);
  EXPECT_NEAR(f.Force(0.2, 0.0, 0.0), 300.0, 1e-12);
  EXPECT_NEAR(f.Force(0.35, 0.0, 0.0), 150.0, 1e-12);
  EXPECT_EQ(f.Force(0.3, 0.0, 0.0), 500.0);
  EXPECT_EQ(f.Force(9.0, 0.0, 0.0), -200.0);
  f.times_s = {0.5};
  f.forces_n = {7.0};
  EXPECT_EQ(f.Force(0.0, 0.0, 0.0), 7.0);
  EXPECT_EQ(f.Force(1.0, 0.0, 0.0), 7.0);
}

TEST(ExternalForce, WorkpieceOnlyPushesBack) {
  ExternalForce f;
  f.kind = ExternalForceKind::kWorkpiece;
  f.workpiece_position_m = 0.05;
  f.workpiece_stiffness_n_per_m = 5e6;
  f.workpiece_damping_n_s_per_m2 = 1e8;
  EXPECT_EQ(f.Force(0.0, 0.049, 1.0), 0.0);
  EXPECT_NEAR(f.Force(0.0, 0.051, 0.0), 5e6 * 1e-3, 1e-9);
  EXPECT_NEAR(f.Force(0.0, 0.051, 0.01), 1e-3 * (5e6 + 1e8 * 0.01), 1e-9);
  EXPECT_EQ(f.Force(0.0, 0.051, -1.0), 0.0);  // leaving fast: never pulls
}

std::string ValidationMessage(const TwoChamberParameters& p) {
  try {
    Validate(p, "press.toml:3");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(TwoChamberParameters, DefaultsAreValidAndSharedKeysAreSpelledAsThePapers) {
  EXPECT_NO_THROW(Validate(TwoChamberParameters{}));
  for (const char* key : {"supply_pressure_pa",
                          "bulk_modulus_pa",
                          "discharge_coefficient",
                          "area_gradient_m",
                          "density_kg_m3",
                          "mass_kg",
                          "max_spool_position_m",
                          "valve_natural_frequency_rad_s",
                          "valve_damping_ratio",
                          "max_command_v",
                          "transition_pressure_pa",
                          "coulomb_friction_n",
                          "viscous_friction_n_s_per_m",
                          "stribeck_excess_friction_n",
                          "stribeck_velocity_m_s",
                          "friction_velocity_scale_m_s",
                          "spring_stiffness_n_per_m",
                          "half_stroke_m",
                          "end_stop_stiffness_n_per_m",
                          "end_stop_damping_n_s_per_m2"}) {
    EXPECT_NE(FindParameter(key), nullptr) << key;
    EXPECT_NE(FindTwoChamberParameter(key), nullptr) << key;
  }
  for (const char* key :
       {"cap_area_m2", "rod_side_area_m2", "cap_dead_volume_m3", "rod_dead_volume_m3",
        "internal_leakage_m3_per_s_pa", "external_leakage_m3_per_s_pa", "tank_pressure_pa",
        "lap_pa_m", "lap_at_m", "lap_pb_m", "lap_bt_m", "cavitation_pressure_pa"}) {
    EXPECT_NE(FindTwoChamberParameter(key), nullptr) << key;
    EXPECT_EQ(FindParameter(key), nullptr) << key;
  }
  // Every member is in the table exactly once: the table is the struct.
  const auto table = TwoChamberParameterTable();
  EXPECT_EQ(table.size() * sizeof(double), sizeof(TwoChamberParameters));
  for (std::size_t i = 0; i < table.size(); ++i)
    for (std::size_t k = i + 1; k < table.size(); ++k) {
      EXPECT_NE(table[i].key, table[k].key);
      EXPECT_NE(table[i].member, table[k].member);
    }
  // The default press: 40 mm bore, 25 mm rod.
  const TwoChamberParameters p;
  EXPECT_NEAR(p.cap_area_m2, M_PI * 0.04 * 0.04 / 4, 1e-18);
  EXPECT_NEAR(p.rod_side_area_m2, M_PI * (0.04 * 0.04 - 0.025 * 0.025) / 4, 1e-18);
}

TEST(TwoChamberParameters, EveryRuleNamesItsKey) {
  const auto broken = [](auto change) {
    TwoChamberParameters p;
    change(p);
    return ValidationMessage(p);
  };
  EXPECT_THAT(broken([](auto& p) { p.rod_side_area_m2 = 1.1 * p.cap_area_m2; }),
              HasSubstr("press.toml:3: parameter rod_side_area_m2 = 0.0013823 m^2 violates the "
                        "rule rod_side_area_m2 <= cap_area_m2 = 0.00125664 m^2"));
  EXPECT_THAT(
      broken([](auto& p) { p.cap_dead_volume_m3 = 0.0; }),
      HasSubstr("press.toml:3: parameter cap_dead_volume_m3 = 0 m^3 violates the rule > 0"));
  EXPECT_THAT(broken([](auto& p) { p.rod_dead_volume_m3 = -1e-6; }),
              HasSubstr("parameter rod_dead_volume_m3 = -1e-06 m^3 violates the rule > 0"));
  EXPECT_THAT(broken([](auto& p) { p.mass_kg = -1.0; }),
              HasSubstr("parameter mass_kg = -1 kg violates the rule > 0"));
  EXPECT_THAT(broken([](auto& p) { p.bulk_modulus_pa = std::nan(""); }),
              HasSubstr("parameter bulk_modulus_pa = nan Pa"));
  EXPECT_THAT(broken([](auto& p) { p.discharge_coefficient = 1.5; }),
              HasSubstr("discharge_coefficient = 1.5 violates the rule in (0, 1]"));
  EXPECT_THAT(broken([](auto& p) { p.lap_pa_m = p.max_spool_position_m; }),
              HasSubstr("parameter lap_pa_m = 0.0005 m violates the rule |lap_pa_m| < "
                        "max_spool_position_m = 0.0005 m"));
  EXPECT_THAT(broken([](auto& p) { p.lap_at_m = -6e-4; }), HasSubstr("parameter lap_at_m"));
  EXPECT_THAT(broken([](auto& p) { p.lap_pb_m = 1e-3; }), HasSubstr("parameter lap_pb_m"));
  EXPECT_THAT(broken([](auto& p) { p.lap_bt_m = -5e-4; }), HasSubstr("parameter lap_bt_m"));
  EXPECT_THAT(broken([](auto& p) { p.lap_bt_m = std::nan(""); }), HasSubstr("lap_bt_m = nan"));
  EXPECT_THAT(broken([](auto& p) { p.tank_pressure_pa = 2e7; }),
              HasSubstr("tank_pressure_pa = 2e+07 Pa violates the rule tank_pressure_pa < "
                        "supply_pressure_pa = 1e+07 Pa"));
  EXPECT_THAT(broken([](auto& p) { p.cavitation_pressure_pa = 0.0; }),
              HasSubstr("cavitation_pressure_pa = 0 Pa violates the rule cavitation_pressure_pa "
                        "< tank_pressure_pa = 0 Pa"));
  EXPECT_THAT(broken([](auto& p) { p.cavitation_pressure_pa = -2e5; }),
              HasSubstr("cavitation_pressure_pa = -200000 Pa violates the rule >= -101325"));
  EXPECT_THAT(broken([](auto& p) { p.seal_friction_n_per_pa = -1e-6; }),
              HasSubstr("seal_friction_n_per_pa"));
  EXPECT_THAT(broken([](auto& p) { p.half_stroke_m = 0.0; }), HasSubstr("half_stroke_m"));
  EXPECT_THROW(TwoChamberPlant{[] {
                 TwoChamberParameters p;
                 p.mass_kg = 0.0;
                 return p;
               }()},
               std::invalid_argument);
}

std::string ForceMessage(const ExternalForce& f) {
  try {
    Validate(f, 0.1, "press.toml:9");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(ExternalForce, EveryRuleNamesItsKey) {
  ExternalForce work;
  work.kind = ExternalForceKind::kWorkpiece;
  work.workpiece_position_m = 0.12;
  EXPECT_THAT(ForceMessage(work),
              HasSubstr("press.toml:9: workpiece_position_m = 0.12 m must lie inside the stroke "
                        "(-0.1, 0.1) m"));
  work.workpiece_position_m = -0.1;
  EXPECT_THAT(ForceMessage(work), HasSubstr("workpiece_position_m"));
  work.workpiece_position_m = 0.05;
  EXPECT_EQ(ForceMessage(work), "");
  work.workpiece_stiffness_n_per_m = 0.0;
  EXPECT_THAT(ForceMessage(work), HasSubstr("workpiece_stiffness_n_per_m = 0 N/m violates the "
                                            "rule > 0"));
  work.workpiece_stiffness_n_per_m = 5e6;
  work.workpiece_damping_n_s_per_m2 = -1.0;
  EXPECT_THAT(ForceMessage(work), HasSubstr("workpiece_damping_n_s_per_m2 = -1"));
  // The plant checks its force against its own stroke.
  TwoChamberParameters p;
  p.half_stroke_m = 0.04;
  work.workpiece_damping_n_s_per_m2 = 0.0;
  EXPECT_THROW(TwoChamberPlant(p, work), std::invalid_argument);

  ExternalForce table;
  table.kind = ExternalForceKind::kTable;
  EXPECT_THAT(ForceMessage(table), HasSubstr("times_s must hold at least one time"));
  table.times_s = {0.0, 1.0};
  table.forces_n = {1.0};
  EXPECT_THAT(ForceMessage(table), HasSubstr("times_s has 2 entries but forces_n has 1"));
  table.forces_n = {1.0, 2.0};
  table.times_s = {0.5, 0.5};
  EXPECT_THAT(ForceMessage(table), HasSubstr("times_s[1] = 0.5 s must be greater than times_s[0]"));
  table.times_s = {0.0, std::nan("")};
  EXPECT_THAT(ForceMessage(table), HasSubstr("times_s[1] = nan s must be finite"));
  table.times_s = {0.0, 1.0};
  table.forces_n = {1.0, INFINITY};
  EXPECT_THAT(ForceMessage(table), HasSubstr("forces_n[1] = inf N must be finite"));
  ExternalForce constant;
  constant.kind = ExternalForceKind::kConstant;
  constant.force_n = std::nan("");
  EXPECT_THAT(ForceMessage(constant), HasSubstr("force_n = nan N must be finite"));
}

}  // namespace
}  // namespace hydroservo
