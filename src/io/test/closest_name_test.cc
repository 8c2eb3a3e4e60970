#include "io/closest_name.h"

#include <gtest/gtest.h>

namespace hydroservo {
namespace {

const std::vector<std::string> kKeys = {"kd_v_s_per_m", "kp_v_per_m", "mass_kg", "max_command_v",
                                        "supply_pressure_pa"};

TEST(ClosestName, OneSlipFindsTheKey) {
  EXPECT_EQ(ClosestName("mas_kg", kKeys), "mass_kg");                        // a deletion
  EXPECT_EQ(ClosestName("kp_v_per_mm", kKeys), "kp_v_per_m");                // an insertion
  EXPECT_EQ(ClosestName("supply_presure_pa", kKeys), "supply_pressure_pa");  // a deletion
  EXPECT_EQ(ClosestName("msas_kg", kKeys), "mass_kg");                       // a swap costs 1
  EXPECT_EQ(ClosestName("kd_v_s_per_mm", kKeys), "kd_v_s_per_m");
}

TEST(ClosestName, ANameWithoutItsUnitFindsTheKey) {
  EXPECT_EQ(ClosestName("final", {"final_m", "initial_m", "kind", "time_s"}), "final_m");
  EXPECT_EQ(ClosestName("mass", kKeys), "mass_kg");
  // Only a unit's part: "supply" is not "supply_pressure_pa" less a unit.
  EXPECT_EQ(ClosestName("supply", kKeys), std::nullopt);
}

TEST(ClosestName, ANameFarFromEveryKeyHasNone) {
  EXPECT_EQ(ClosestName("bogus_key_m", kKeys), std::nullopt);
  EXPECT_EQ(ClosestName("kg", kKeys), std::nullopt);
  // Two edits in a short name are a third of it: another word, not a slip.
  EXPECT_EQ(ClosestName("ab", {"cd"}), std::nullopt);
  EXPECT_EQ(ClosestName(std::string(100000, 'k'), kKeys), std::nullopt);
}

}  // namespace
}  // namespace hydroservo
