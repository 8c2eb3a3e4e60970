// Absolute tolerances are bounded relative to each state's scale, as the relative one is: every
// atol at 1e300 let rosenbrock end the default run at 16.4 mm instead of 38.9 mm, with exit 0.

#include <stdexcept>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "simulation/simulator.h"
#include "simulation/test/validation_error_of.h"

namespace hydroservo {
namespace {

using ::testing::HasSubstr;

TEST(AbsoluteToleranceBound, EveryToleranceAt1e300IsRefusedNamingTheFirstState) {
  Scenario s;
  s.solver.method = SolverMethod::kRosenbrock;
  for (const char* name :
       {"position_m", "velocity_m_s", "load_pressure_pa", "spool_position_m", "spool_velocity_m_s"})
    s.solver.absolute_tolerance.Set(name, 1e300);
  EXPECT_THAT(ValidationErrorOf(s), HasSubstr("solver atol_position_m = 1e+300 m"));
  EXPECT_THAT(ValidationErrorOf(s), HasSubstr("must be <= 0.01 m"));
}

// The load pressure's default is 5 Pa, 1e-6 of the paper's 5 MPa supply: the bound is 0.5 MPa.
TEST(AbsoluteToleranceBound, TheBoundIsATenthOfTheStatesScale) {
  Scenario s;
  s.solver.absolute_tolerance.Set("load_pressure_pa", 5e5);
  EXPECT_EQ(ValidationErrorOf(s), "no error");
  s.solver.absolute_tolerance.Set("load_pressure_pa", 5.01e5);
  EXPECT_THAT(ValidationErrorOf(s), HasSubstr("solver atol_load_pressure_pa = 501000 Pa"));
  EXPECT_THAT(ValidationErrorOf(s), HasSubstr("must be <= 500000 Pa"));
}

TEST(AbsoluteToleranceBound, TheScaleCountsAsItMultipliesEveryTolerance) {
  Scenario s;
  s.solver.absolute_tolerance_scale = 1e5;
  EXPECT_EQ(ValidationErrorOf(s), "no error");
  s.solver.absolute_tolerance_scale = 2e5;
  EXPECT_THAT(ValidationErrorOf(s), HasSubstr("solver atol_position_m = 0.02 m (after "
                                              "absolute_tolerance_scale) must be <= 0.01 m"));
}

}  // namespace
}  // namespace hydroservo
