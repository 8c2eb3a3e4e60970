#include "io/scenario_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "io/test/scenario_error_of.h"

namespace hydroservo {
namespace {

using ::testing::HasSubstr;

TEST(ScenarioFile, EmptyFileIsTheDefaultScenario) {
  const Scenario s = ParseScenario("", "empty.toml");
  EXPECT_TRUE(std::holds_alternative<MicrocontrollerPdOptions>(s.controller));
  EXPECT_EQ(s.reference.StepTarget(), 0.039);
  EXPECT_EQ(std::get<PlantParameters>(s.plant).bulk_modulus_pa, 3.6e8);
}

TEST(ScenarioFile, ReadsEveryTable) {
  const Scenario s = ParseScenario(R"(
[plant]
parameter_set = "paper-table1"
mass_kg = 20
[initial]
position_m = -0.05
[sensor]
adc_bits = 12
noise_std_v = 0.001
seed = 9
[controller]
kind = "pd_microcontroller"
kp_v_per_m = 500
[reference]
kind = "press_stroke"
press_speed_m_s = 0.02
[simulation]
duration_s = 2.5
output_step_s = 0.002
[solver]
method = "rk4"
fixed_step_s = 2e-5
atol_load_pressure_pa = 1
)",
                                   "all.toml");
  EXPECT_EQ(std::get<PlantParameters>(s.plant).bulk_modulus_pa, 7.6e8);
  EXPECT_EQ(std::get<PlantParameters>(s.plant).mass_kg, 20.0);
  EXPECT_EQ(s.initial_state.Find("position_m"), -0.05);
  EXPECT_EQ(s.sensor.adc_bits, 12);
  EXPECT_EQ(s.sensor.seed, 9u);
  EXPECT_EQ(std::get<MicrocontrollerPdOptions>(s.controller).kp_v_per_m, 500.0);
  EXPECT_FALSE(s.reference.is_step());
  EXPECT_EQ(s.duration_s, 2.5);
  EXPECT_EQ(s.solver.method, SolverMethod::kRk4);
  EXPECT_EQ(s.solver.absolute_tolerance.Find("load_pressure_pa"), 1.0);
}

TEST(ScenarioFile, OpenLoopTakesItsCommandInVolts) {
  const Scenario s = ParseScenario(R"(
[controller]
kind = "open_loop"
[command]
kind = "sine"
amplitude_v = 1.5
frequency_hz = 1
)",
                                   "sine.toml");
  EXPECT_FALSE(s.closed_loop());
  EXPECT_NEAR(std::get<OpenLoopOptions>(s.controller).command_v.Value(0.25), 1.5, 1e-12);
}

TEST(ScenarioFile, ErrorsNameTheFileTheLineAndTheKey) {
  EXPECT_THAT(
      ErrorOf("[plant]\nmass_kg = -9.19\n"),
      HasSubstr(
          "s.toml:2:11: [plant] mass_kg: parameter mass_kg = -9.19 kg violates the rule > 0"));
  EXPECT_THAT(ErrorOf("[plant]\nmas_kg = 9\n"),
              HasSubstr("s.toml:2:1: unknown key \"mas_kg\" in [plant]; allowed here:"));
  EXPECT_THAT(ErrorOf("[plant]\nmas_kg = 1\n"), HasSubstr("(did you mean \"mass_kg\"?)"));
  EXPECT_THAT(ErrorOf("[solvr]\n"), HasSubstr("(did you mean \"solver\"?)"));
  EXPECT_THAT(ErrorOf("[plant]\nmas_kg = 9\n"), HasSubstr("mass_kg"));
  EXPECT_THAT(ErrorOf("[solvr]\n"), HasSubstr("s.toml:1:2: unknown key \"solvr\" in [top level]"));
  EXPECT_THAT(ErrorOf("[plant]\nmass_kg = \"heavy\"\n"),
              HasSubstr("s.toml:2:11: [plant] mass_kg: must be a number"));
  EXPECT_THAT(ErrorOf("[plant]\nmass_kg = nan\n"), HasSubstr("must be a finite number"));
  EXPECT_THAT(ErrorOf("[plant\nmass_kg = 1\n"), HasSubstr("s.toml:1:"));
  EXPECT_THAT(ErrorOf("[plant\nmass_kg = 1\n"), HasSubstr("malformed TOML"));
  EXPECT_THAT(ErrorOf("[controller]\nkind = \"pid\"\n"),
              HasSubstr("[controller] kind = \"pid\" is not allowed; allowed: pd_microcontroller"));
  EXPECT_THAT(ErrorOf("[controller]\nsample_period_s = 0\n"),
              HasSubstr("s.toml:2:19: [controller] sample_period_s = 0 must be > 0"));
  EXPECT_THAT(ErrorOf("[controller]\ndelay_samples = 1.5\n"), HasSubstr("must be a whole number"));
  EXPECT_THAT(ErrorOf("[plant]\nparameter_set = \"x\"\n"),
              HasSubstr("allowed: paper-5.2, paper-table1"));
  EXPECT_THAT(ErrorOf("[initial]\nposition_m = 0.5\n"), HasSubstr("outside the stroke"));
  EXPECT_THAT(ErrorOf("[controller]\nkind = \"open_loop\"\n"),
              HasSubstr("needs a [command] table"));
  EXPECT_THAT(ErrorOf("[command]\nkind = \"step\"\n"),
              HasSubstr("it needs [controller] kind = \"open_loop\""));
  EXPECT_THAT(ErrorOf("[reference]\nkind = \"sine\"\nfrequency_hz = -1\n"),
              HasSubstr("must be > 0"));
  EXPECT_THAT(ErrorOf("[solver]\nmethod = \"euler\"\n"),
              HasSubstr("allowed: auto, dopri5, rosenbrock, bdf, rk4"));
  EXPECT_THAT(ErrorOf("[solver]\nrelative_tolerance = 1\n"),
              HasSubstr("relative_tolerance = 1 must lie in [2.22e-14, 0.1]"));
  EXPECT_THAT(ErrorOf("[reference]\nkind = \"step\"\nfinal_m = 0.15\n"),
              HasSubstr("the position reference reaches 0.15 m at t = 0 s, outside the stroke "
                        "[-0.1, 0.1] m"));
  // Approach 50 mm and press 150 mm from -75 mm: it would end at +125 mm, beyond the stop.
  EXPECT_THAT(ErrorOf("[initial]\nposition_m = -0.075\n[reference]\nkind = \"press_stroke\"\n"
                      "press_distance_m = 0.15\n[simulation]\nduration_s = 10\n"),
              HasSubstr("reaches 0.125 m at t = "));
  // A continuous controller reads the position exactly: a sensor model would change nothing.
  EXPECT_THAT(ErrorOf("[controller]\nkind = \"pd_continuous\"\n[sensor]\nnoise_std_v = 0.1\n"),
              HasSubstr("s.toml:3:1: sensor: is the potentiometer a sampled controller reads"));
  EXPECT_THAT(ErrorOf("[controller]\nkind = \"pd_continuous\"\n[sensor]\nnoise_std_v = 0.1\n"),
              HasSubstr("[controller] kind = \"pd_continuous\" is continuous or open loop"));
}

TEST(ScenarioFile, MissingFileIsAClearError) {
  try {
    LoadScenario("/nonexistent/scenario.toml");
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/scenario.toml: cannot open the scenario file"));
  }
}

TEST(ScenarioFile, ShippedExamplesLoad) {
  for (const char* name : {"paper_mcu.toml", "paper_continuous.toml", "paper_open_loop_sine.toml",
                           "press_stroke.toml", "press_single_rod.toml"})
    EXPECT_NO_THROW(LoadScenario(std::string(HYDROSERVO_EXAMPLES_DIR) + "/" + name)) << name;
}

TEST(ScenarioFile, PaperMcuExampleIsTheDefaultScenario) {
  const Scenario file = LoadScenario(std::string(HYDROSERVO_EXAMPLES_DIR) + "/paper_mcu.toml");
  const Scenario builtin = DefaultScenario();
  const SimulationResult a = Simulate(file), b = Simulate(builtin);
  ASSERT_EQ(a.signals.size(), b.signals.size());
  for (std::size_t i = 0; i < a.signals.size(); ++i)
    ASSERT_EQ(a.signals.Column("position_m")[i], b.signals.Column("position_m")[i]);
}

}  // namespace
}  // namespace hydroservo
