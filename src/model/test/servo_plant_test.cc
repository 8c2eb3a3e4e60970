#include "model/servo_plant.h"

#include <cmath>

#include <gtest/gtest.h>

#include "model/derived.h"

namespace hydroservo {
namespace {

TEST(LoadFlow, FollowsTheOrificeRootAboveTheTransitionPressure) {
  const PlantParameters p = ParameterSet("paper-5.2");
  const ServoPlant plant(p);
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
  const ServoPlant plant(p);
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
  const ServoPlant plant(p);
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
  const ServoPlant plant(p);
  EXPECT_EQ(plant.EndStopForce(0.099, 1.0), 0.0);
  EXPECT_NEAR(plant.EndStopForce(0.1 + 1e-5, 0.0), -p.end_stop_stiffness_n_per_m * 1e-5, 1e-9);
  EXPECT_GT(plant.EndStopForce(-0.1 - 1e-5, 0.0), 0.0);
  EXPECT_EQ(plant.EndStopForce(0.1 + 1e-6, -10.0), 0.0);  // leaving fast: no sticking force
}

TEST(Derivatives, ShiftForCommandEqualsAFreshEvaluation) {
  const ServoPlant plant(ParameterSet("paper-5.2"));
  const PlantState x{0.01, 0.05, 2e5, 1e-4, 1e-3};
  PlantState a, b;
  plant.Derivatives(x, 3.0, SpoolMode::kFree, a);
  plant.Derivatives(x, 12.0, SpoolMode::kFree, b);  // beyond saturation: 10 V counts
  plant.ShiftDerivativeForCommand(a, 3.0, 12.0, SpoolMode::kFree);
  for (std::size_t i = 0; i < x.size(); ++i) EXPECT_NEAR(a[i], b[i], 1e-12 * (1 + std::abs(b[i])));
}

TEST(SpoolStop, HoldMarginSaysWhenTheCommandPullsTheSpoolOff) {
  const ServoPlant plant(ParameterSet("paper-5.2"));
  EXPECT_GE(plant.StopHoldMargin(10.0, SpoolMode::kAtPositiveStop), 0.0);
  EXPECT_LT(plant.StopHoldMargin(9.9, SpoolMode::kAtPositiveStop), 0.0);
  EXPECT_GE(plant.StopHoldMargin(-10.0, SpoolMode::kAtNegativeStop), 0.0);
  EXPECT_LT(plant.StopHoldMargin(0.0, SpoolMode::kAtNegativeStop), 0.0);
  PlantState x{0, 0, 0, 2.5e-4, 0.1};
  EXPECT_EQ(plant.Capture(x), SpoolMode::kAtPositiveStop);
  EXPECT_EQ(x[kSpool], 2.38e-4);
  EXPECT_EQ(x[kSpoolVelocity], 0.0);
}

}  // namespace
}  // namespace hydroservo
