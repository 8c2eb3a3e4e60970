#include "model/linearize.h"

#include <cmath>

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>

#include "model/derived.h"
#include "model/load_pressure_plant.h"
#include "model/plant_jacobian.h"
#include "simulation/simulator.h"

namespace hydroservo {
namespace {

// The slope the tanh smoothing of Coulomb and Stribeck friction adds at velocity v, (F_c + F_s
// e^{-(v/v_st)^2}) sech^2(v / v_s) / v_s: a numerical device the linearization leaves out
// (issue 25.8: at rest it damped the paper's oil column as 247 N s/m of viscous friction).
double SmoothingSlope(const PlantParameters& p, double v) {
  const double th = std::tanh(v / p.friction_velocity_scale_m_s);
  const double level =
      p.coulomb_friction_n +
      p.stribeck_excess_friction_n * std::exp(-std::pow(v / p.stribeck_velocity_m_s, 2));
  return level * (1.0 - th * th) / p.friction_velocity_scale_m_s;
}

// Issue 25.8: with a real Coulomb friction (50 N over v_s = 1 mm/s) the at-rest model saw the
// hydraulic resonance damped at 2.3; without the smoothing's slope it is the oil column's own.
TEST(Linearize, TheFrictionsSmoothingIsNoDampingAtRest) {
  PlantParameters p = ParameterSet("paper-5.2");
  p.coulomb_friction_n = 50.0;
  const Linearization rest = Linearize(p, {});
  const Linearization moving = Linearize(p, {0.0, 0.0, 0.05});
  EXPECT_EQ(rest.friction_slope_n_s_per_m, p.viscous_friction_n_s_per_m);
  EXPECT_NEAR(rest.hydraulic_damping_ratio, moving.hydraulic_damping_ratio,
              1e-6 * moving.hydraulic_damping_ratio);
  // The same damping as without any Coulomb friction: the oil column's and the leakage's own.
  p.coulomb_friction_n = 0.0;
  EXPECT_EQ(rest.hydraulic_damping_ratio, Linearize(p, {}).hydraulic_damping_ratio);
}

TEST(Linearize, JacobianMatchesFiniteDifferencesOfTheModel) {
  const PlantParameters p = ParameterSet("paper-5.2");
  const LoadPressurePlant plant(p);
  for (const OperatingPoint op : {OperatingPoint{0.0, 0.0, 0.0}, OperatingPoint{1e-4, 1.5e6, 0.04},
                                  OperatingPoint{-5e-5, -2e6, -0.002}}) {
    const Linearization lin = Linearize(p, op);
    const StateVector x0{0.01, op.velocity_m_s, op.load_pressure_pa, op.spool_position_m, 0.0};
    const double u0 = op.spool_position_m / p.spool_gain_m_per_v();
    const StateVector step{1e-7, 1e-7, 1.0, 1e-10, 1e-8};
    for (int j = 0; j < 5; ++j) {
      StateVector up = x0, down = x0, fu{}, fd{};
      up[static_cast<std::size_t>(j)] += step[static_cast<std::size_t>(j)];
      down[static_cast<std::size_t>(j)] -= step[static_cast<std::size_t>(j)];
      plant.Derivatives(0.0, up, u0, kSpoolFree, fu);
      plant.Derivatives(0.0, down, u0, kSpoolFree, fd);
      for (int i = 0; i < 5; ++i) {
        double fdiff = (fu[static_cast<std::size_t>(i)] - fd[static_cast<std::size_t>(i)]) /
                       (2 * step[static_cast<std::size_t>(j)]);
        if (i == 1 && j == 1) fdiff += SmoothingSlope(p, op.velocity_m_s) / p.mass_kg;
        EXPECT_NEAR(lin.model.a(i, j), fdiff, 1e-6 * std::max(1.0, std::abs(fdiff)))
            << "A(" << i << "," << j << ") at x_v = " << op.spool_position_m;
      }
    }
    // The analytic Jacobian against the plant's own, by automatic differentiation, less the
    // smoothing's slope.
    const PlantJacobian ad = plant.Linearize(0.0, x0, u0);
    for (int i = 0; i < 5; ++i) {
      for (int j = 0; j < 5; ++j) {
        const double want =
            ad.a(i, j) + (i == 1 && j == 1 ? SmoothingSlope(p, op.velocity_m_s) / p.mass_kg : 0.0);
        EXPECT_NEAR(lin.model.a(i, j), want, 1e-9 * std::max(1.0, std::abs(want)))
            << "A(" << i << "," << j << ")";
      }
      EXPECT_NEAR(lin.model.b(i, 0), ad.b(i), 1e-9 * std::max(1.0, std::abs(ad.b(i))));
    }
    StateVector fu{}, fd{};
    plant.Derivatives(0.0, x0, u0 + 1e-3, kSpoolFree, fu);
    plant.Derivatives(0.0, x0, u0 - 1e-3, kSpoolFree, fd);
    EXPECT_NEAR(lin.model.b(4, 0), (fu[4] - fd[4]) / 2e-3, 1e-9 * lin.model.b(4, 0));
  }
}

TEST(Linearize, ThirdOrderFormKeepsTheValveAndTheLowFrequencyGain) {
  const PlantParameters p = ParameterSet("paper-5.2");
  const Linearization lin = Linearize(p, {});
  // Eq. 10's form with the valve's w_e and zeta; the hydraulic pair is cut. Its frequency is the
  // eigenvalue pair of the Jacobian's position-velocity-pressure block: sqrt(4 beta_e A^2 / (V_t
  // m)) = 608 rad/s (the friction's smoothing adds no slope: the linearization leaves it out).
  Eigen::EigenSolver<Eigen::MatrixXd> block(lin.model.a.topLeftCorner(3, 3));
  double pair = 0.0;
  for (Eigen::Index i = 0; i < 3; ++i)
    if (block.eigenvalues()(i).imag() != 0.0) pair = std::abs(block.eigenvalues()(i));
  EXPECT_NEAR(lin.hydraulic_natural_frequency_rad_s, pair, 1e-9 * pair);
  EXPECT_NEAR(lin.hydraulic_natural_frequency_rad_s, Derive(p).hydraulic_natural_frequency_rad_s,
              0.02 * 608);
  EXPECT_TRUE(lin.third_order_fair);
  // The state space and the factored transfer function are the same system.
  const TransferFunction from_ss = ToTransferFunction(lin.model);
  for (double w : {0.5, 10.0, 100.0, 600.0, 5000.0})
    EXPECT_NEAR(std::abs(from_ss.FrequencyResponse(w) / lin.full.FrequencyResponse(w)), 1.0, 1e-6)
        << w;
  // The full and reduced models agree at low frequency and differ near w_h.
  const double w_low = 1.0;
  EXPECT_NEAR(std::abs(lin.full.FrequencyResponse(w_low)) /
                  std::abs(lin.third_order.FrequencyResponse(w_low)),
              1.0, 1e-3);
  // At rest the velocity gain is the no-load speed per volt, less the tanh friction's damping.
  const double kq_ku_a =
      Derive(p).c0 * std::sqrt(p.supply_pressure_pa) * p.spool_gain_m_per_v() / p.piston_area_m2;
  EXPECT_NEAR(lin.velocity_gain_m_s_per_v / kq_ku_a, 1.0, 0.05);
}

TEST(Linearize, VelocityGainPredictsTheNonlinearModelsSlowMotion) {
  // Held 0.5 V with the piston moving fast enough for friction to be flat (tanh saturated):
  // linearize there and compare the steady speed of the nonlinear simulation.
  PlantParameters p = ParameterSet("paper-5.2");
  Scenario s;
  std::get<PlantParameters>(s.plant) = p;
  s.controller = OpenLoopOptions{Reference::Step({0.5, 0.5, 0.0})};
  s.duration_s = 0.3;
  const double v = Simulate(s).signals.Column("velocity_m_s").back();
  const double pl = p.coulomb_friction_n / p.piston_area_m2;
  const Linearization lin = Linearize(p, {0.5 * p.spool_gain_m_per_v(), pl, v});
  EXPECT_NEAR(v, lin.velocity_gain_m_s_per_v * 0.5, 0.01 * v);
}

}  // namespace
}  // namespace hydroservo
