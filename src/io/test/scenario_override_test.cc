#include "io/scenario_override.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "io/scenario_file.h"

namespace hydroservo {
namespace {

using ::testing::HasSubstr;

const char* kBase = "[plant]\nmass_kg = 9.19\n\n[sensor]\nadc_bits = 10\n";

TEST(OverrideTable, SetsKeysAndKeepsIntegersWhole) {
  const toml::table base = ParseToml(kBase, "b.toml");
  const toml::table t = OverrideTable(
      base, {{"plant.mass_kg", 20.0}, {"sensor.adc_bits", 12.0}, {"simulation.duration_s", 0.5}});
  EXPECT_EQ(t["plant"]["mass_kg"].value<double>(), 20.0);
  EXPECT_TRUE(t["sensor"]["adc_bits"].is_integer());
  EXPECT_EQ(t["sensor"]["adc_bits"].value<std::int64_t>(), 12);
  EXPECT_EQ(t["simulation"]["duration_s"].value<double>(), 0.5);  // a table it lacked
  EXPECT_EQ(base["plant"]["mass_kg"].value<double>(), 9.19);      // the base is left as it was
  // A fraction goes in as it is: the reader refuses it for a whole-number key ...
  EXPECT_THAT(
      [&] {
        OverrideScenario(base, "b.toml", {{"sensor.adc_bits", 10.5}});
      },
      ::testing::ThrowsMessage<WholeNumberError>(HasSubstr("adc_bits")));
  // ... and takes it for a real one the file wrote without a decimal point.
  const toml::table whole_mass = ParseToml("[plant]\nmass_kg = 5\n", "w.toml");
  EXPECT_EQ(std::get<PlantParameters>(
                OverrideScenario(whole_mass, "w.toml", {{"plant.mass_kg", 5.5}}).plant)
                .mass_kg,
            5.5);
}

TEST(OverrideScenario, ReadsAsTheFileWithTheValueWrittenIn) {
  // The reference: the same file with the new value written in by hand.
  const Scenario by_hand =
      ParseScenario("[plant]\nmass_kg = 20.0\n\n[sensor]\nadc_bits = 12\n", "h.toml");
  const Scenario overridden = OverrideScenario(
      ParseToml(kBase, "b.toml"), "b.toml", {{"plant.mass_kg", 20.0}, {"sensor.adc_bits", 12.0}});
  EXPECT_EQ(std::get<PlantParameters>(overridden.plant).mass_kg,
            std::get<PlantParameters>(by_hand.plant).mass_kg);
  EXPECT_EQ(overridden.sensor.adc_bits, by_hand.sensor.adc_bits);
}

}  // namespace
}  // namespace hydroservo
