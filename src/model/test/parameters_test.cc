#include "model/parameters.h"

#include <cmath>
#include <limits>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "model/derived.h"
#include "model/load_pressure_plant.h"

namespace hydroservo {
namespace {

using ::testing::HasSubstr;

// Section 5.2 prints C_0 = 4.9427e-5 and gamma = 2.917e9; DESIGN.md derives the rest.
TEST(DerivedQuantities, ReproduceThePapersPrintedConstants) {
  const DerivedQuantities d = Derive(ParameterSet("paper-5.2"));
  EXPECT_NEAR(d.c0, 4.9427e-5, 4.9427e-5 * 1e-4);
  EXPECT_NEAR(d.gamma, 2.917e9, 2.917e9 * 2e-4);
  EXPECT_NEAR(d.alpha, 1.416e10, 1.416e10 * 5e-4);  // the paper misprints 7.2e9
  EXPECT_NEAR(d.max_flow_m3_s, 2.630e-5, 2.630e-5 * 5e-4);
  EXPECT_NEAR(d.no_load_speed_m_s, 0.1096, 0.1096 * 5e-4);
  EXPECT_NEAR(d.hydraulic_natural_frequency_rad_s, 608.2, 608.2 * 2e-4);
  EXPECT_DOUBLE_EQ(d.stall_force_n, 5e6 * 2.4e-4);
}

TEST(DerivedQuantities, Table1SetDiffersInBulkModulusLeakageAndFriction) {
  const PlantParameters t1 = ParameterSet("paper-table1");
  EXPECT_EQ(t1.bulk_modulus_pa, 7.6e8);
  EXPECT_EQ(t1.leakage_m3_per_s_pa, 5e-13);
  EXPECT_EQ(t1.coulomb_friction_n, 0.3063);
  // w_h scales with sqrt(beta_e).
  EXPECT_NEAR(Derive(t1).hydraulic_natural_frequency_rad_s, 608.19 * std::sqrt(7.6e8 / 3.6e8), 0.1);
}

TEST(ValveCoefficients, MatchFiniteDifferencesOfTheModelsOrifice) {
  // The plant's own load flow, regularized below p_cr: K_q and K_c must be its slopes, also near
  // P_s, where the plain root's slopes are 20 % off (a drop of 1e5 Pa = p_cr).
  const PlantParameters p = ParameterSet("paper-5.2");
  const LoadPressurePlant plant(p);
  for (const auto& [xv, pl] : {std::pair{1e-4, 1.5e6}, std::pair{1e-4, 4.9e6},
                               std::pair{-2e-4, 3e6}, std::pair{-5e-5, -4.95e6}}) {
    SCOPED_TRACE(::testing::Message() << "x_v = " << xv << ", P_L = " << pl);
    const ValveCoefficients v = LinearizeValve(p, xv, pl);
    const double h_x = 1e-9, h_p = 10.0;
    const double kq = (plant.LoadFlow(xv + h_x, pl) - plant.LoadFlow(xv - h_x, pl)) / (2 * h_x);
    const double kc = -(plant.LoadFlow(xv, pl + h_p) - plant.LoadFlow(xv, pl - h_p)) / (2 * h_p);
    EXPECT_NEAR(v.flow_gain_m2_s / kq, 1.0, 1e-6);
    EXPECT_NEAR(v.flow_pressure_m3_per_s_pa / kc, 1.0, 1e-6);
  }
  EXPECT_THROW(LinearizeValve(p, 1e-4, 5e6), std::invalid_argument);
  EXPECT_THROW(LinearizeValve(p, 1.0, 0.0), std::invalid_argument);  // beyond the stops
}

TEST(ParameterValidation, NamesTheParameterTheValueAndTheRule) {
  PlantParameters p = ParameterSet("paper-5.2");
  p.mass_kg = -1.0;
  try {
    Validate(p, "here");
    FAIL() << "a negative mass was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("here: parameter mass_kg = -1 kg violates the rule > 0"));
  }
}

TEST(ParameterValidation, RejectsEveryKindOfBadValue) {
  for (const ParameterInfo& info : ParameterTable()) {
    for (double bad : {std::numeric_limits<double>::quiet_NaN(),
                       std::numeric_limits<double>::infinity(), -1.0}) {
      PlantParameters p = ParameterSet("paper-5.2");
      p.*info.member = bad;
      EXPECT_THROW(Validate(p), std::invalid_argument) << info.key << " = " << bad;
    }
    if (info.min_exclusive) {
      PlantParameters p = ParameterSet("paper-5.2");
      p.*info.member = info.min_value;
      EXPECT_THROW(Validate(p), std::invalid_argument) << info.key << " = 0";
    }
  }
  PlantParameters p = ParameterSet("paper-5.2");
  p.discharge_coefficient = 1.5;
  EXPECT_THROW(Validate(p), std::invalid_argument);
  EXPECT_NO_THROW(Validate(ParameterSet("paper-table1")));
}

TEST(ParameterSets, UnknownNameListsTheAllowedSets) {
  try {
    ParameterSet("paper-5.3");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("paper-5.2, paper-table1"));
  }
}

}  // namespace
}  // namespace hydroservo
