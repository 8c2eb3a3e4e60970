#include "model/steady_motion.h"

#include <cmath>
#include <stdexcept>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "model/linearize.h"
#include "model/load_pressure_plant.h"
#include "model/plant_linearization.h"
#include "model/two_chamber_plant.h"

namespace hydroservo {
namespace {

using ::testing::HasSubstr;
using TC = TwoChamberPlant;

// The example press's cylinder with nothing but the valve's edges and the areas: no friction, no
// leakage, an orifice root exact to 1e-12 at the drops here (p_cr = 1 Pa).
TwoChamberParameters FrictionlessSingleRod() {
  TwoChamberParameters p;
  p.internal_leakage_m3_per_s_pa = 0.0;
  p.coulomb_friction_n = 0.0;
  p.viscous_friction_n_s_per_m = 0.0;
  p.transition_pressure_pa = 1.0;
  return p;
}

// A single-rod cylinder in steady motion with no load: each chamber's flow A v through its edge,
// Q = C_d w x_v sqrt(2 dp / rho), and the forces A1 P1 = A2 P2. With a = A2 / A1 extending
// (P->A, B->T): P2 = a^2 P_s / (1 + a^3), P1 = a P2; retracting (P->B, A->T): P2 = P_s / (1 + a^3).
struct SingleRodSteadyMotion {
  double cap_pa, rod_pa, spool_m;
};

SingleRodSteadyMotion Analytic(const TwoChamberParameters& p, double v_m_s) {
  const double a = p.rod_side_area_m2 / p.cap_area_m2;
  const double ps = p.supply_pressure_pa;
  const double rod_pa = v_m_s > 0 ? a * a * ps / (1 + a * a * a) : ps / (1 + a * a * a);
  const double cap_pa = a * rod_pa;
  const double drop_pa = v_m_s > 0 ? ps - cap_pa : cap_pa;  // across the cap side's open edge
  const double spool_m =
      p.cap_area_m2 * v_m_s /
      (p.discharge_coefficient * p.area_gradient_m * std::sqrt(2.0 * drop_pa / p.density_kg_m3));
  return {cap_pa, rod_pa, spool_m};
}

TEST(SteadyMotion, SingleRodExtendingAndRetractingMatchTheOrificeEquations) {
  const TwoChamberParameters p = FrictionlessSingleRod();
  const TC plant(p);
  for (double v_m_s : {0.05, -0.08}) {
    SCOPED_TRACE(v_m_s);
    const SteadyMotion s = FindSteadyMotion(plant, StateVector{}, 0.02, v_m_s);
    const SingleRodSteadyMotion want = Analytic(p, v_m_s);
    EXPECT_NEAR(s.x[TC::kCapPressure], want.cap_pa, 1e-9 * p.supply_pressure_pa);
    EXPECT_NEAR(s.x[TC::kRodPressure], want.rod_pa, 1e-9 * p.supply_pressure_pa);
    EXPECT_NEAR(s.x[TC::kSpoolPosition], want.spool_m, 1e-9 * std::abs(want.spool_m));
    EXPECT_NEAR(s.command_v, want.spool_m / p.spool_gain_m_per_v(), 1e-9 * std::abs(s.command_v));
    EXPECT_EQ(s.x[TC::kPosition], 0.02);
    EXPECT_EQ(s.x[TC::kVelocity], v_m_s);
    EXPECT_NEAR(s.x[TC::kSpoolVelocity], 0.0, 1e-20);
  }
}

// At rest the seal's leakage C_i (P1 - P2) passes in through one edge and out through the other,
// so with equal edges and P_t = 0 the drops match: P1 + P2 = P_s, and A1 P1 = A2 P2.
TEST(SteadyMotion, AtRestTheLeakageSetsThePressures) {
  TwoChamberParameters p = FrictionlessSingleRod();
  p.internal_leakage_m3_per_s_pa = 1e-13;
  const TC plant(p);
  const SteadyMotion s = FindSteadyMotion(plant, StateVector{}, 0.0, 0.0);
  const double a = p.rod_side_area_m2 / p.cap_area_m2;
  EXPECT_NEAR(s.x[TC::kCapPressure], a * p.supply_pressure_pa / (1 + a), 1e-6);
  EXPECT_NEAR(s.x[TC::kRodPressure], p.supply_pressure_pa / (1 + a), 1e-6);
  // The cap side drains through A->T: the spool sits just below the null.
  EXPECT_LT(s.x[TC::kSpoolPosition], 0.0);
  EXPECT_GT(s.x[TC::kSpoolPosition], -1e-2 * p.max_spool_position_m);
}

// An overlapped valve (each edge closed for 20 % of the spool's stroke past the null) opens only
// past its lap: the edge's opening x_v + u, so the motion's spool is the critical centre's plus
// the overlap. A slow motion's start (1 % of the stroke) lies in the closed band, where Newton has
// no direction: "no unique steady state ... give external_leakage_m3_per_s_pa or a velocity" was
// printed for a motion with both.
TEST(SteadyMotion, AnOverlappedValveMovesPastItsClosedBand) {
  TwoChamberParameters p = FrictionlessSingleRod();
  const double lap_m = -0.2 * p.max_spool_position_m;
  p.lap_pa_m = p.lap_at_m = p.lap_pb_m = p.lap_bt_m = lap_m;
  const TC plant(p);
  for (double v_m_s : {0.0016, -0.0016, 0.05}) {
    SCOPED_TRACE(v_m_s);
    const SteadyMotion s = FindSteadyMotion(plant, StateVector{}, 0.0, v_m_s);
    const SingleRodSteadyMotion want = Analytic(p, v_m_s);
    EXPECT_NEAR(s.x[TC::kCapPressure], want.cap_pa, 1e-9 * p.supply_pressure_pa);
    EXPECT_NEAR(s.x[TC::kSpoolPosition], want.spool_m + std::copysign(std::abs(lap_m), v_m_s),
                1e-9 * p.max_spool_position_m);
  }
}

TEST(SteadyMotion, RefusesWhatTheValveCannotDeliver) {
  const TC plant(FrictionlessSingleRod());
  EXPECT_THAT([&] { FindSteadyMotion(plant, StateVector{}, 0.0, 2.0); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("beyond the valve's")));
}

TEST(SteadyMotion, AClosedValveWithNoLeakageHasNoUniqueRest) {
  const TC plant(FrictionlessSingleRod());
  EXPECT_THAT([&] { FindSteadyMotion(plant, StateVector{}, 0.0, 0.0); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("no unique steady state")));
}

// The symmetric, critical-centre, mid-stroke two-chamber plant is the paper's (two_chamber_plant_
// test.cc): linearized at rest with P1 = P2 = P_s / 2, it must be the analytic linearization of
// the load-pressure model. That rest is a steady state but not the only one (a closed critical
// centre holds any equal pressures), so it is given, not searched; at the null every edge is
// closed and the slopes come from the two sides, which agree. The chambers' sum pressure adds a
// pole that no input reaches: the responses must agree.
TEST(PlantLinearization, SymmetricTwoChamberAtRestIsTheLoadPressureModelsAnalyticOne) {
  PlantParameters pp = ParameterSet("paper-5.2");
  pp.half_stroke_m = 0.05;  // the paper's 200 mm stroke does not fit its V_t
  const TC plant(SymmetricTwoChamber(pp));
  SteadyMotion rest;
  rest.x[TC::kCapPressure] = rest.x[TC::kRodPressure] = pp.supply_pressure_pa / 2;
  EXPECT_THAT([&] { FindSteadyMotion(plant, rest.x, 0.0, 0.0); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("no unique steady state")));
  const PlantLinearization lin = LinearizePlant(plant, rest);
  EXPECT_FALSE(lin.one_sided.has_value());
  const TransferFunction analytic = Linearize(pp, {}).full;
  for (double w : {0.1, 1.0, 30.0, 100.0, 400.0, 2000.0}) {
    const Complex want = analytic.FrequencyResponse(w), got = lin.full.FrequencyResponse(w);
    EXPECT_LT(std::abs(got - want), 1e-6 * std::abs(want)) << "at " << w << " rad/s";
  }
}

// The paper's own plant through the general path equals its analytic linearization.
TEST(PlantLinearization, LoadPressurePlantMatchesItsAnalyticLinearization) {
  const PlantParameters pp = ParameterSet("paper-5.2");
  const LoadPressurePlant plant(pp);
  const PlantLinearization lin = LinearizePlant(plant, FindSteadyMotion(plant, {}, 0.0, 0.0));
  const TransferFunction analytic = Linearize(pp, {}).full;
  for (double w : {0.1, 10.0, 100.0, 1000.0}) {
    const Complex want = analytic.FrequencyResponse(w), got = lin.full.FrequencyResponse(w);
    EXPECT_LT(std::abs(got - want), 1e-6 * std::abs(want)) << "at " << w << " rad/s";
  }
}

// A single-rod cylinder at rest behind a critical centre: extending, the cap side fills from
// P_s - P1; retracting, it drains with P1. Their flow gains differ by sqrt((P_s - P1) / P1), so
// the model holds for one direction only, and says so; at a velocity it holds without a warning,
// with the velocity gain of the steady motions around it.
TEST(PlantLinearization, SingleRodAtNullIsOneSidedAndSaysSo) {
  TwoChamberParameters p = FrictionlessSingleRod();
  p.internal_leakage_m3_per_s_pa = 1e-13;
  const TC plant(p);
  const PlantLinearization at_rest = LinearizePlant(plant, FindSteadyMotion(plant, {}, 0.0, 0.0));
  ASSERT_TRUE(at_rest.one_sided.has_value());
  EXPECT_THAT(*at_rest.one_sided, HasSubstr("valve edge"));
  const PlantLinearization moving = LinearizePlant(plant, FindSteadyMotion(plant, {}, 0.0, 0.05));
  EXPECT_FALSE(moving.one_sided.has_value());
  // The velocity gain of the model, |G(jw)| w as w -> 0 (the position's integrator), against the
  // steady motions' own: the command two nearby speeds need, dv/du = 2 h / (u(v+h) - u(v-h)).
  const double h = 1e-4;
  const double du_v = FindSteadyMotion(plant, {}, 0.0, 0.05 + h).command_v -
                      FindSteadyMotion(plant, {}, 0.0, 0.05 - h).command_v;
  const double w = 1e-4;
  EXPECT_NEAR(std::abs(moving.full.FrequencyResponse(w)) * w, 2 * h / du_v, 1e-4 * 2 * h / du_v);
}

}  // namespace
}  // namespace hydroservo
