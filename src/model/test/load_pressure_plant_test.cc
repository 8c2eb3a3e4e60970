#include "model/load_pressure_plant.h"

#include <cmath>

#include <gtest/gtest.h>

#include "model/derived.h"
#include "model/plant_jacobian.h"

namespace hydroservo {
namespace {

TEST(LoadFlow, FollowsTheOrificeRootAboveTheTransitionPressure) {
  const PlantParameters p = ParameterSet("paper-5.2");
  const LoadPressurePlant plant(p);
  const double c0 = Derive(p).c0;
  // Above p_cr the regularized root differs from sqrt(dp) by about (p_cr / dp)^2 / 4.
  for (double pl : {-4e6, -1e6, 0.0, 1e6, 4e6}) {
    for (double xv : {-2e-4, -1e-5, 1e-5, 2e-4}) {
      const double drop = p.supply_pressure_pa - (xv >= 0 ? pl : -pl);
      const double exact = c0 * xv * std::sqrt(drop);
      const double bound = 0.3 * std::pow(p.transition_pressure_pa / drop, 2);
      EXPECT_NEAR(plant.LoadFlow(xv, pl) / exact, 1.0, bound) << xv << " " << pl;
    }
  }
}

TEST(LoadFlow, IsContinuousWithFiniteSlopeAtZeroDropAndReversesBeyond) {
  const PlantParameters p = ParameterSet("paper-5.2");
  const LoadPressurePlant plant(p);
  const double xv = p.max_spool_position_m;
  const double ps = p.supply_pressure_pa;
  EXPECT_DOUBLE_EQ(plant.LoadFlow(xv, ps), 0.0);
  // Slope at dp = 0 is C_0 x_v / sqrt(p_cr), finite.
  const double h = 1.0;
  const double slope = (plant.LoadFlow(xv, ps - h) - plant.LoadFlow(xv, ps + h)) / (2 * h);
  EXPECT_NEAR(slope, Derive(p).c0 * xv / std::sqrt(p.transition_pressure_pa), 1e-6 * slope);
  EXPECT_LT(plant.LoadFlow(xv, ps + 1e4), 0.0);  // back into the supply when P_L > P_s
  EXPECT_DOUBLE_EQ(plant.LoadFlow(0.0, 1e6), 0.0);
}

TEST(Friction, IsSmoothedCoulombPlusViscousAndOdd) {
  PlantParameters p = ParameterSet("paper-5.2");
  p.viscous_friction_n_s_per_m = 50.0;
  const LoadPressurePlant plant(p);
  const double vs = p.friction_velocity_scale_m_s;
  for (double v : {1e-5, 1e-4, 1e-3, 5e-3, 0.05}) {
    const double expected = p.coulomb_friction_n * std::tanh(v / vs) + 50.0 * v;
    EXPECT_NEAR(plant.FrictionForce(v), expected, 1e-14);
    EXPECT_DOUBLE_EQ(plant.FrictionForce(-v), -plant.FrictionForce(v));
  }
  EXPECT_DOUBLE_EQ(plant.FrictionForce(0.0), 0.0);
}

TEST(EndStops, PushBackOnlyBeyondTheStrokeAndNeverPull) {
  const PlantParameters p = ParameterSet("paper-5.2");
  const LoadPressurePlant plant(p);
  EXPECT_EQ(plant.EndStopForce(0.099, 1.0), 0.0);
  EXPECT_NEAR(plant.EndStopForce(0.1 + 1e-5, 0.0), -p.end_stop_stiffness_n_per_m * 1e-5, 1e-9);
  EXPECT_GT(plant.EndStopForce(-0.1 - 1e-5, 0.0), 0.0);
  EXPECT_EQ(plant.EndStopForce(0.1 + 1e-6, -10.0), 0.0);  // leaving fast: no sticking force
}

TEST(Derivatives, ShiftForCommandEqualsAFreshEvaluation) {
  const LoadPressurePlant plant(ParameterSet("paper-5.2"));
  const StateVector x{0.01, 0.05, 2e5, 1e-4, 1e-3};
  StateVector a{}, b{};
  plant.Derivatives(0.0, x, 3.0, kSpoolFree, a);
  plant.Derivatives(0.0, x, 12.0, kSpoolFree, b);  // beyond saturation: 10 V counts
  plant.ShiftDerivativeForCommand(a, 3.0, 12.0, kSpoolFree);
  for (std::size_t i = 0; i < x.size(); ++i) EXPECT_NEAR(a[i], b[i], 1e-12 * (1 + std::abs(b[i])));
}

TEST(SpoolStop, HoldMarginSaysWhenTheCommandPullsTheSpoolOff) {
  const LoadPressurePlant plant(ParameterSet("paper-5.2"));
  const SpoolValve& spool = *plant.spool();
  EXPECT_GE(spool.HoldMargin(10.0, kSpoolAtPositiveStop), 0.0);
  EXPECT_LT(spool.HoldMargin(9.9, kSpoolAtPositiveStop), 0.0);
  EXPECT_GE(spool.HoldMargin(-10.0, kSpoolAtNegativeStop), 0.0);
  EXPECT_LT(spool.HoldMargin(0.0, kSpoolAtNegativeStop), 0.0);
  StateVector x{0, 0, 0, 2.5e-4, 0.1};
  // The free mode's one witness is the stop; its reset captures the spool there.
  ASSERT_EQ(plant.witnesses(kSpoolFree).size(), 1u);
  EXPECT_LT(plant.WitnessValue(0, x, 0.0, kSpoolFree), 0.0);
  EXPECT_EQ(plant.Reset(0, x, kSpoolFree), kSpoolAtPositiveStop);
  EXPECT_EQ(x[kSpool], 2.38e-4);
  EXPECT_EQ(x[kSpoolVelocity], 0.0);
  // Held, its witness depends on the command: the release.
  ASSERT_EQ(plant.witnesses(kSpoolAtPositiveStop).size(), 1u);
  EXPECT_TRUE(plant.witnesses(kSpoolAtPositiveStop)[0].depends_on_command);
  EXPECT_EQ(plant.Reset(0, x, kSpoolAtPositiveStop), kSpoolFree);
}

// The Jacobian by automatic differentiation against central differences of the same right-hand
// side, at states off the equilibrium where every term (friction, orifice on both sides of its
// transition, end stop) contributes.
TEST(Linearize, AutomaticDifferentiationAgreesWithCentralDifferences) {
  PlantParameters p = ParameterSet("paper-5.2");
  p.viscous_friction_n_s_per_m = 30.0;
  p.stribeck_excess_friction_n = 0.2;
  p.spring_stiffness_n_per_m = 1e4;
  const LoadPressurePlant plant(p);
  const StateVector states[] = {{0.01, 0.05, 2e5, 1e-4, 1e-3},
                                {-0.02, -0.002, -3e6, -2e-4, 0.05},
                                {0.1 + 1e-3, 0.01, 4.99e6, 5e-5, 0.0},
                                {0.0, 0.0, 3e4, 1e-6, 0.0}};
  const double scales[] = {1e-3, 1e-3, 1e3, 1e-7, 1e-5};
  for (const StateVector& x : states) {
    const PlantJacobian j = plant.Linearize(0.0, x, 2.0);
    for (int c = 0; c <= 5; ++c) {
      StateVector hi = x, lo = x, dhi{}, dlo{};
      double u_hi = 2.0, u_lo = 2.0, h;
      if (c < 5) {
        h = 1e-4 * std::max(std::abs(x[c]), scales[c]);
        hi[c] += h, lo[c] -= h;
      } else {
        h = 1e-4;
        u_hi += h, u_lo -= h;
      }
      plant.Derivatives(0.0, hi, u_hi, kSpoolFree, dhi);
      plant.Derivatives(0.0, lo, u_lo, kSpoolFree, dlo);
      for (int r = 0; r < 5; ++r) {
        const double fd = (dhi[r] - dlo[r]) / (2 * h);
        const double ad = c < 5 ? j.a(r, c) : j.b(r);
        EXPECT_NEAR(ad, fd, 1e-5 * std::abs(fd) + 1e-9 * j.a.cwiseAbs().row(r).maxCoeff())
            << "row " << r << " column " << c << " at x1 = " << x[0];
      }
    }
  }
}

}  // namespace
}  // namespace hydroservo
