// The press cycle's tables in a scenario file: [pressure_sensors] and [controller] kind =
// "press_cycle", and the messages of their bad values.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "io/test/scenario_error_of.h"

#include "io/scenario_file.h"

namespace hydroservo {
namespace {

using ::testing::HasSubstr;

// The press cycle on the two-chamber plant: the controller that reads the transducers.
constexpr const char* kPress =
    "[plant]\nkind = \"two_chamber\"\n[controller]\nkind = \"press_cycle\"\n";

TEST(PressScenario, ReadsThePressureSensors) {
  const Scenario s = ParseScenario(std::string(kPress) + R"(
[pressure_sensors]
min_pressure_pa = -1e5
max_pressure_pa = 25e6
adc_bits = 14
noise_std_pa = 2000
seed = 77
)",
                                   "p.toml");
  EXPECT_EQ(s.pressure_sensors.min_pressure_pa, -1e5);
  EXPECT_EQ(s.pressure_sensors.max_pressure_pa, 25e6);
  EXPECT_EQ(s.pressure_sensors.adc_bits, 14);
  EXPECT_EQ(s.pressure_sensors.noise_std_pa, 2000.0);
  EXPECT_EQ(s.pressure_sensors.seed, 77u);
  // Unset, the full scale is the plant's supply pressure.
  EXPECT_FALSE(ParseScenario(std::string(kPress) + "[pressure_sensors]\nadc_bits = 10\n", "q.toml")
                   .pressure_sensors.max_pressure_pa.has_value());
}

TEST(PressScenario, PressureSensorsNoControllerReadsAreRefused) {
  EXPECT_THAT(
      ErrorOf("[pressure_sensors]\nadc_bits = 10\n"),
      HasSubstr("s.toml:1:1: pressure_sensors: is read by the press_cycle controller only"));
}

TEST(PressScenario, BadPressureSensorsNameTheLineAndKey) {
  EXPECT_THAT(ErrorOf("[pressure_sensors]\nmin_pressure_pa = 2e6\nmax_pressure_pa = 1e6\n"),
              HasSubstr("s.toml:3:19: [pressure_sensors] max_pressure_pa = 1e+06 must be above "
                        "min_pressure_pa = 2e+06"));
  // The paper-5.2 plant's supply is 5 MPa.
  EXPECT_THAT(ErrorOf("[pressure_sensors]\nmin_pressure_pa = 6e6\n"),
              HasSubstr("s.toml:2:19: [pressure_sensors] min_pressure_pa = 6e+06 must be below "
                        "the full scale, the plant's supply_pressure_pa = 5e+06 as "
                        "max_pressure_pa is unset"));
  EXPECT_THAT(ErrorOf("[pressure_sensors]\nadc_bits = 30\n"),
              HasSubstr("s.toml:2:12: [pressure_sensors] adc_bits = 30 must be in [0, 24]"));
  EXPECT_THAT(ErrorOf("[pressure_sensors]\nnoise_std_pa = -1\n"),
              HasSubstr("[pressure_sensors] noise_std_pa = -1 must be >= 0"));
  EXPECT_THAT(ErrorOf("[pressure_sensors]\nrange_pa = 1\n"),
              HasSubstr("unknown key \"range_pa\" in [pressure_sensors]"));
}

TEST(PressScenario, BadPressCycleKeysNameTheLineAndKey) {
  const std::string head = "[controller]\nkind = \"press_cycle\"\n";
  EXPECT_THAT(ErrorOf(head + "contact_force_n = 6000\n"),
              HasSubstr("s.toml:3:19: [controller] contact_force_n = 6000 must be below "
                        "press_force_n = 5000"));
  EXPECT_THAT(ErrorOf(head + "return_position_m = -0.15\n"),
              HasSubstr("s.toml:3:21: [controller] return_position_m = -0.15 must lie inside the "
                        "stroke (-0.1, 0.1) m (plant half_stroke_m = 0.1)"));
  EXPECT_THAT(ErrorOf(head + "force_kp_v_per_n = 0\n"),
              HasSubstr("[controller] force_kp_v_per_n = 0 must be > 0"));
  EXPECT_THAT(ErrorOf(head + "dwell_s = -1\n"),
              HasSubstr("[controller] dwell_s = -1 must be >= 0"));
  EXPECT_THAT(ErrorOf(head + "press_force = 1\n"),
              HasSubstr("unknown key \"press_force\" in [controller]"));
}

TEST(PressScenario, ThePaperPlantIsRefusedNamingItsKind) {
  EXPECT_THAT(ErrorOf("[controller]\nkind = \"press_cycle\"\n"),
              HasSubstr("s.toml:2:8: [controller] kind: controller kind press_cycle estimates the "
                        "piston force from the "
                        "chamber pressures cap_pressure_pa and rod_pressure_pa, which the "
                        "load_pressure plant lacks: it needs [plant] kind = \"two_chamber\""));
}

}  // namespace
}  // namespace hydroservo
