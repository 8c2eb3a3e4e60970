// The writer against the reader: a written scenario reads back as the same run, bit for bit.

#include "io/scenario_toml.h"

#include <algorithm>

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "io/scenario_file.h"
#include "io/signals_csv.h"
#include "simulation/simulator.h"

namespace hydroservo {
namespace {

using ::testing::HasSubstr;

// The run of `s` and of its file agree byte for byte, and the file is a fixed point.
void ExpectRoundTrip(Scenario s, const std::string& what) {
  s.duration_s = std::min(s.duration_s, 0.3);  // a short run: every block has acted
  const std::string text = ScenarioToToml(s);
  const Scenario back = ParseScenario(text, what + ".toml");
  EXPECT_EQ(ScenarioToToml(back), text) << what;
  EXPECT_EQ(SignalsToCsv(Simulate(back).signals), SignalsToCsv(Simulate(s).signals)) << what;
}

TEST(ScenarioToToml, EveryExampleReadsBackAsTheSameRun) {
  for (const char* name : {"paper_continuous.toml", "paper_mcu.toml", "paper_open_loop_sine.toml",
                           "press_single_rod.toml", "press_stroke.toml"})
    ExpectRoundTrip(LoadScenario(std::string(HYDROSERVO_EXAMPLES_DIR) + "/" + name), name);
  ExpectRoundTrip(DefaultScenario(), "default");
}

TEST(ScenarioToToml, KeysBesideTheExamplesReadBackAsTheSameRun) {
  const Scenario s = ParseScenario(R"(
[plant]
mass_kg = 12.345678901234567
coulomb_friction_n = 0.1
[sensor]
adc_bits = 12
noise_std_v = 0.001
seed = 7
[controller]
kind = "pid_microcontroller"
kp_v_per_m = 1234.5678901234567
ki_v_per_m_s = 0.1
anti_windup = "back_calculation"
acceleration_feedforward_v_s2_per_m = -0.003
delay_samples = 2
derivative_filter_time_constant_s = 0
[reference]
kind = "ramp"
rate_m_per_s = 0.1
final_m = 0.02
[initial]
position_m = -0.001
[solver]
method = "rk4"
fixed_step_s = 2e-5
atol_load_pressure_pa = 3
)",
                                   "pid.toml");
  ExpectRoundTrip(s, "pid");
  for (const char* kind : {"state_feedback_continuous", "sliding_mode_microcontroller",
                           "feedback_linearization_"
                           "microcontroller"}) {
    Scenario law = s;
    law.controller =
        ParseScenario(fmt::format("[controller]\nkind = \"{}\"\n", kind), "law.toml").controller;
    ExpectRoundTrip(law, kind);
  }
}

TEST(ScenarioToToml, TwoChamberForcesReadBackAsTheSameRun) {
  for (const char* force : {"kind = \"constant\"\nforce_n = 300",
                            "kind = \"table\"\ntimes_s = [0, 0.1]\nforces_n = [0, 500.5]",
                            "kind = \"workpiece\"\nworkpiece_position_m = 0.01"}) {
    const Scenario s = ParseScenario(fmt::format(R"([plant]
kind = "two_chamber"
[external_force]
{}
[controller]
kind = "pid_microcontroller"
[reference]
kind = "sine"
amplitude_m = 0.01
frequency_hz = 2
)",
                                                 force),
                                     "two.toml");
    ExpectRoundTrip(s, force);
  }
}

TEST(ScenarioToToml, RefusesWhatAFileCannotSay) {
  Scenario s = DefaultScenario();
  s.reference = Reference::Chirp({});
  EXPECT_THROW(ScenarioToToml(s), std::invalid_argument);
  s = DefaultScenario();
  s.solver.absolute_tolerance_scale = 1e-4;
  try {
    ScenarioToToml(s);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("absolute_tolerance_scale"));
  }
}

}  // namespace
}  // namespace hydroservo
