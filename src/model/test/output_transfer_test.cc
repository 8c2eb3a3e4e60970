// The linearization to the piston force and the chamber pressures (OutputTransfer, and the paper
// plant's analytic load_pressure and force), each against a reference computed another way.

#include <algorithm>
#include <cmath>
#include <complex>
#include <stdexcept>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "linear/balance.h"
#include "model/linearize.h"
#include "model/parameters.h"
#include "model/plant_linearization.h"
#include "model/steady_motion.h"
#include "model/two_chamber_plant.h"

namespace hydroservo {
namespace {

using TC = TwoChamberPlant;

// C (jw I - A)^-1 B of the model with the output row c, straight from the matrices.
Complex Response(const StateSpace& s, const Eigen::RowVectorXd& c, double w_rad_s) {
  const auto n = s.a.rows();
  const Eigen::MatrixXcd m =
      Complex(0.0, w_rad_s) * Eigen::MatrixXcd::Identity(n, n) - s.a.cast<Complex>();
  return (c.cast<Complex>() * m.partialPivLu().solve(s.b.cast<Complex>()))(0);
}

// Sorted by real part, then imaginary: two lists of the same roots compare entry by entry.
std::vector<Complex> Sorted(std::vector<Complex> r) {
  std::sort(r.begin(), r.end(), [](const Complex& a, const Complex& b) {
    return a.real() != b.real() ? a.real() < b.real() : a.imag() < b.imag();
  });
  return r;
}

void ExpectSameRoots(const std::vector<Complex>& got, const std::vector<Complex>& want) {
  ASSERT_EQ(got.size(), want.size());
  const std::vector<Complex> g = Sorted(got), w = Sorted(want);
  for (std::size_t i = 0; i < g.size(); ++i)
    EXPECT_LT(std::abs(g[i] - w[i]), 1e-6 * std::abs(w[i])) << g[i] << " against " << w[i];
}

// A's eigenvalues, A balanced first (its entries span 1e13: unbalanced, they lose 3 digits).
std::vector<Complex> Eigenvalues(Eigen::MatrixXd a) {
  Balance(a);
  const Eigen::VectorXcd e = a.eigenvalues();
  return {e.begin(), e.end()};
}

// The eigenvalues of A but the one at the origin (the position's integrator, which no force or
// pressure sees when nothing depends on the position).
std::vector<Complex> EigenvaluesButTheIntegrator(const Eigen::MatrixXd& a) {
  const std::vector<Complex> e = Eigenvalues(a);
  double fastest = 0.0;
  for (const Complex& v : e) fastest = std::max(fastest, std::abs(v));
  std::vector<Complex> kept;
  for (const Complex& v : e)
    if (std::abs(v) > 1e-9 * fastest) kept.push_back(v);
  return kept;
}

// The example press's cylinder (viscous friction 100 N s/m) extending at 5 cm/s: each output's
// transfer function against (1) the state space with the output row written from the equations
// (F = A1 P1 - A2 P2, P1, P2), at frequencies from 0.1 rad/s to past the valve; (2) the DC gain of
// the nonlinear plant's steady motions, dY/du = (Y(v+h) - Y(v-h)) / (u(v+h) - u(v-h)) at the same
// position; (3) the poles: A's eigenvalues but the position's integrator.
TEST(OutputTransfer, SingleRodForceAndChamberPressuresAgreeWithTheStateSpaceAndTheSteadyMotions) {
  const TwoChamberParameters p;
  const TC plant(p);
  const double v_m_s = 0.05, h_m_s = 1e-4;
  const PlantLinearization lin = LinearizePlant(plant, FindSteadyMotion(plant, {}, 0.0, v_m_s));
  ASSERT_FALSE(lin.one_sided.has_value());
  const SteadyMotion up = FindSteadyMotion(plant, {}, 0.0, v_m_s + h_m_s),
                     down = FindSteadyMotion(plant, {}, 0.0, v_m_s - h_m_s);
  const double du_v = up.command_v - down.command_v;
  const auto n = lin.model.a.rows();
  struct Case {
    const char* signal;
    Eigen::RowVectorXd c;
    double dc_gain;
  };
  const auto row = [&](double cap, double rod) {
    Eigen::RowVectorXd c = Eigen::RowVectorXd::Zero(n);
    c(TC::kCapPressure) = cap;
    c(TC::kRodPressure) = rod;
    return c;
  };
  const auto force = [&](const SteadyMotion& s) {
    return p.cap_area_m2 * s.x[TC::kCapPressure] - p.rod_side_area_m2 * s.x[TC::kRodPressure];
  };
  const Case cases[] = {
      {"piston_force_n", row(p.cap_area_m2, -p.rod_side_area_m2), (force(up) - force(down)) / du_v},
      {"cap_pressure_pa", row(1.0, 0.0),
       (up.x[TC::kCapPressure] - down.x[TC::kCapPressure]) / du_v},
      {"rod_pressure_pa", row(0.0, 1.0),
       (up.x[TC::kRodPressure] - down.x[TC::kRodPressure]) / du_v}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.signal);
    const TransferFunction g = OutputTransfer(plant, lin, c.signal);
    for (double w : {0.1, 3.0, 100.0, 1000.0, 5000.0}) {
      const Complex want = Response(lin.model, c.c, w), got = g.FrequencyResponse(w);
      EXPECT_LT(std::abs(got - want), 1e-6 * std::abs(want)) << "at " << w << " rad/s";
    }
    // The steady motions' slope is a difference over 0.2 mm/s of a curve: 1e-4 of the gain.
    EXPECT_NEAR(g.DcGain(), c.dc_gain, 1e-4 * std::abs(c.dc_gain));
    ExpectSameRoots(g.Poles(), EigenvaluesButTheIntegrator(lin.model.a));
  }
  // The force's DC gain is the viscous friction's: at steady motion the piston force is the
  // friction, b v plus a constant, and dv/du is the position's velocity gain.
  EXPECT_NEAR(OutputTransfer(plant, lin, "piston_force_n").DcGain(),
              p.viscous_friction_n_s_per_m * 2 * h_m_s / du_v,
              1e-3 * p.viscous_friction_n_s_per_m * 2 * h_m_s / du_v);
  // The position through the same path is the linearization's own transfer function.
  const TransferFunction position = OutputTransfer(plant, lin, "position_m");
  for (double w : {0.1, 100.0, 3000.0})
    EXPECT_LT(std::abs(position.FrequencyResponse(w) - lin.full.FrequencyResponse(w)),
              1e-9 * std::abs(lin.full.FrequencyResponse(w)));
  EXPECT_THAT([&] { OutputTransfer(plant, lin, "no_such_signal"); },
              ::testing::ThrowsMessage<std::invalid_argument>(
                  ::testing::HasSubstr("the two_chamber plant has no signal no_such_signal")));
}

// The paper's plant, analytically: P_L / u and A P_L / u against the 5-state model's row x3 (and
// A x3) at several frequencies; the DC gain against DESIGN 2's steady state: with no spring the
// piston moves at v = K_v u and A P_L = f v holds it, so P_L / u = f K_v / A; with a spring k the
// piston stands, the valve's flow K_q x_v goes to the leakage, P_L / u = k_u K_q / (C_tm + K_c).
// The poles: the valve's pair and the hydraulic pair w_h, zeta_h (with no spring the integrator
// cancels); with a spring, A's eigenvalues.
TEST(OutputTransfer, PaperPlantLoadPressureAndForceMatchTheClosedForms) {
  PlantParameters p = ParameterSet("paper-5.2");
  p.viscous_friction_n_s_per_m = 200.0;
  for (double k_n_per_m : {0.0, 5e4}) {
    SCOPED_TRACE(k_n_per_m);
    p.spring_stiffness_n_per_m = k_n_per_m;
    const Linearization lin = Linearize(p, {});
    Eigen::RowVectorXd pressure_row = Eigen::RowVectorXd::Zero(5);
    pressure_row(2) = 1.0;
    for (double w : {0.1, 10.0, 100.0, 600.0, 3000.0}) {
      const Complex want = Response(lin.model, pressure_row, w);
      EXPECT_LT(std::abs(lin.load_pressure.FrequencyResponse(w) - want), 1e-9 * std::abs(want));
      EXPECT_LT(std::abs(lin.force.FrequencyResponse(w) - p.piston_area_m2 * want),
                1e-9 * p.piston_area_m2 * std::abs(want));
    }
    const double dc_pa_per_v =
        k_n_per_m == 0.0
            ? p.viscous_friction_n_s_per_m * lin.velocity_gain_m_s_per_v / p.piston_area_m2
            : p.spool_gain_m_per_v() * lin.flow_gain_m2_s /
                  (p.leakage_m3_per_s_pa + lin.flow_pressure_m3_per_s_pa);
    EXPECT_NEAR(lin.load_pressure.DcGain(), dc_pa_per_v, 1e-9 * dc_pa_per_v);
    EXPECT_NEAR(lin.force.DcGain(), p.piston_area_m2 * dc_pa_per_v,
                1e-9 * p.piston_area_m2 * dc_pa_per_v);
    if (k_n_per_m == 0.0) {
      const double we = p.valve_natural_frequency_rad_s, ze = p.valve_damping_ratio;
      const double wh = lin.hydraulic_natural_frequency_rad_s, zh = lin.hydraulic_damping_ratio;
      const auto pair = [](double wn, double zeta) {
        const Complex root = std::sqrt(Complex(zeta * zeta - 1.0, 0.0));
        return std::vector<Complex>{wn * (-zeta + root), wn * (-zeta - root)};
      };
      std::vector<Complex> want = pair(we, ze);
      for (const Complex& r : pair(wh, zh)) want.push_back(r);
      ExpectSameRoots(lin.load_pressure.Poles(), want);
    } else {
      ExpectSameRoots(lin.load_pressure.Poles(), Eigenvalues(lin.model.a));
    }
  }
}

}  // namespace
}  // namespace hydroservo
