#include "model/plausible_values.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "model/two_chamber_parameters.h"

namespace hydroservo {
namespace {

using ::testing::HasSubstr;

TEST(PlausibleValues, TheShippedParameterSetsAndTheDefaultPressRaiseNone) {
  for (const std::string& name : ParameterSetNames())
    EXPECT_THAT(ImplausibleValues(ParameterTable(), ParameterSet(name)), ::testing::IsEmpty())
        << name;
  EXPECT_THAT(ImplausibleValues(TwoChamberParameterTable(), TwoChamberParameters{}),
              ::testing::IsEmpty());
}

// Issue 25.6: cap_area_m2 = 3117.2 (mm^2 typed as m^2) ran 6.1 M steps to a 1.3e10 N force.
TEST(PlausibleValues, AUnitSlipIsNamedWithItsKeyAndTheLikelySlip) {
  TwoChamberParameters p;
  p.cap_area_m2 = 3117.2;
  p.supply_pressure_pa = 160.0;  // 160 bar typed as Pa
  const std::vector<std::string> w = ImplausibleValues(TwoChamberParameterTable(), p);
  ASSERT_EQ(w.size(), 2u);
  EXPECT_THAT(w[0] + w[1], HasSubstr("[plant] cap_area_m2 = 3117.2 m^2 is above 1 m^2, beyond "
                                     "any real servo press: mm^2 typed as m^2?"));
  EXPECT_THAT(w[0] + w[1], HasSubstr("supply_pressure_pa = 160 Pa is below 100000 Pa"));
  EXPECT_THAT(w[0] + w[1], HasSubstr("bar or MPa typed as Pa?"));
  // At the bounds themselves: no warning.
  EXPECT_FALSE(ImplausibleValue("mass_kg", 1e6, "kg").has_value());
  EXPECT_TRUE(ImplausibleValue("mass_kg", 1e-4, "kg").has_value());
  EXPECT_FALSE(ImplausibleValue("no_such_key", 1e300, "kg").has_value());
}

}  // namespace
}  // namespace hydroservo
