// Differential test: the adaptive dopri5, which steps across unchanged samples and locates the
// spool-stop events on its dense output, against a fixed small-step rk4 that ends a step at every
// sample and at every output. Every controller kind, on a step, a press stroke and a ramp with
// velocity feedforward.
//
// The reference: rk4 at h = 1e-5 s. Its global error scales with (h w)^4 for the fastest mode of
// the loop, the hydraulic one at w_h = 608 rad/s: (6e-3)^4 ~ 1e-9 of the motion, far below the
// 1e-7 m asked of dopri5 (which is its position tolerance). Halving h moved the rk4 result by
// 8e-14 m on the default scenario (measured once, by hand), so the gap is dopri5's own error.
// Position within 1e-7 m: dopri5's per-state absolute tolerance on the position. An ADC count is
// 0.2 mm, so a sampled loop whose runs differ by 1e-7 m reads the same counts almost surely; a run
// that releases the spool late or misses an event is off by millimetres.

#include <cmath>
#include <iterator>
#include <string>
#include <tuple>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "io/scenario_file.h"
#include "simulation/simulator.h"

namespace hydroservo {
namespace {

struct Case {
  std::string name;
  std::string controller;  // the [controller] table's body
};

struct Motion {
  std::string name;
  std::string scenario;     // [initial], [reference], [simulation]
  std::string feedforward;  // extra [controller] keys for the laws that take feedforward
};

const Case kControllers[] = {
    {"pd_microcontroller", "kind = \"pd_microcontroller\""},
    {"pd_firmware", "kind = \"pd_microcontroller\"\nfirmware = true"},
    {"pd_continuous", "kind = \"pd_continuous\""},
    {"pid_microcontroller", "kind = \"pid_microcontroller\""},
    {"pid_firmware",
     "kind = \"pid_microcontroller\"\nfirmware = true\nvelocity_feedforward_v_s_per_m = 0.0"},
    {"pid_continuous", "kind = \"pid_continuous\""},
    {"state_feedback_microcontroller", "kind = \"state_feedback_microcontroller\""},
    {"state_feedback_continuous", "kind = \"state_feedback_continuous\""},
    {"sliding_mode_microcontroller", "kind = \"sliding_mode_microcontroller\""},
    {"sliding_mode_continuous", "kind = \"sliding_mode_continuous\""},
    {"feedback_linearization_microcontroller", "kind = \"feedback_linearization_microcontroller\""},
    {"feedback_linearization_continuous", "kind = \"feedback_linearization_continuous\""},
    // Feedforward alone holds a steady command below the maximum while the spool's overshoot
    // carries it onto the stop: the case that once left the spool held there.
    {"feedforward_only_microcontroller",
     "kind = \"pid_microcontroller\"\nkp_v_per_m = 0.0\nki_v_per_m_s = 0.0\nkd_v_s_per_m = 0.0"},
    {"feedforward_only_continuous",
     "kind = \"pid_continuous\"\nkp_v_per_m = 0.0\nki_v_per_m_s = 0.0\nkd_v_s_per_m = 0.0"},
};

const Motion kMotions[] = {
    {"step", "[reference]\nkind = \"step\"\nfinal_m = 0.039\n[simulation]\nduration_s = 0.8\n", ""},
    {"press_stroke",
     "[initial]\nposition_m = -0.075\n"
     "[reference]\nkind = \"press_stroke\"\nstart_m = -0.075\nrest_s = 0.05\n"
     "approach_distance_m = 0.05\napproach_speed_m_s = 0.1\npress_distance_m = 0.05\n"
     "press_speed_m_s = 0.05\ndwell_s = 0.1\nreturn_speed_m_s = 0.1\nacceleration_m_s2 = 2.0\n"
     "[simulation]\nduration_s = 3.0\n",
     ""},
    {"feedforward_ramp",
     "[reference]\nkind = \"ramp\"\nrate_m_per_s = 0.02\nfinal_m = 0.05\n"
     "[simulation]\nduration_s = 0.6\n",
     "velocity_feedforward_v_s_per_m = 490.0\n"},
};

bool TakesFeedforward(const std::string& controller) {
  return (controller.find("pid_") != std::string::npos ||
          controller.find("state_feedback_") != std::string::npos) &&
         controller.find("firmware") == std::string::npos;
}

Scenario Build(const Case& c, const Motion& m, const std::string& solver) {
  std::string text = "[controller]\n" + c.controller + "\n";
  if (TakesFeedforward(c.controller)) text += m.feedforward;
  text += m.scenario + "[solver]\n" + solver + "\n";
  return ParseScenario(text, c.name + "-" + m.name + ".toml");
}

double MaxPositionGap(const SignalLog& a, const SignalLog& b, double* at_s) {
  EXPECT_EQ(a.size(), b.size());
  double gap = 0.0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
    const double d = std::abs(a.Column("position_m")[i] - b.Column("position_m")[i]);
    if (d > gap) gap = d, *at_s = a.Column("t_s")[i];
  }
  return gap;
}

void ExpectAgreement(const Case& c, const Motion& m) {
  SCOPED_TRACE(c.name + " on " + m.name);
  const SignalLog adaptive = Simulate(Build(c, m, "method = \"dopri5\"")).signals;
  const SignalLog fixed = Simulate(Build(c, m, "method = \"rk4\"\nfixed_step_s = 1e-5")).signals;
  double at_s = 0.0;
  EXPECT_LT(MaxPositionGap(adaptive, fixed, &at_s), 1e-7) << "largest at t = " << at_s;
}

// One test per controller and motion (42), so that ctest -j spreads them.
class AdaptiveMatchesFixedSmallSteps
    : public testing::TestWithParam<std::tuple<std::size_t, std::size_t>> {};

TEST_P(AdaptiveMatchesFixedSmallSteps, OnEveryControllerAndMotion) {
  const auto [controller, motion] = GetParam();
  ExpectAgreement(kControllers[controller], kMotions[motion]);
}

INSTANTIATE_TEST_SUITE_P(
    SolverAgreement, AdaptiveMatchesFixedSmallSteps,
    testing::Combine(testing::Range<std::size_t>(0, std::size(kControllers)),
                     testing::Range<std::size_t>(0, std::size(kMotions))),
    [](const testing::TestParamInfo<std::tuple<std::size_t, std::size_t>>& info) {
      return kControllers[std::get<0>(info.param)].name + "_on_" +
             kMotions[std::get<1>(info.param)].name;
    });

TEST(SolverAgreement, OpenLoopCommandsAgreeToo) {
  // An open-loop sine whose peaks drive the spool onto its stops and back.
  const Case open{"open_loop", "kind = \"open_loop\""};
  const Motion sine{"sine",
                    "[command]\nkind = \"sine\"\namplitude_v = 12.0\nfrequency_hz = 2.0\n"
                    "[simulation]\nduration_s = 1.0\n",
                    ""};
  ExpectAgreement(open, sine);
}

TEST(SolverAgreement, FeedforwardAloneReleasesTheSpoolItOvershotOntoTheStop) {
  // 490 V s/m times 0.02 m/s is a steady 9.8 V: the spool's second-order response (zeta = 0.7
  // overshoots by 4.6 %) carries it from 0.98 x_v,max onto the stop, which must let it go at once,
  // so it settles at k_u u, not on the stop.
  const Scenario s = Build(kControllers[12], kMotions[2], "method = \"dopri5\"");
  const SignalLog log = Simulate(s).signals;
  const double steady_command_v = log.Column("command_v").back();
  ASSERT_LT(steady_command_v, 0.99 * std::get<PlantParameters>(s.plant).max_command_v);
  EXPECT_NEAR(log.Column("spool_position_m").back(),
              std::get<PlantParameters>(s.plant).max_spool_position_m * steady_command_v /
                  std::get<PlantParameters>(s.plant).max_command_v,
              1e-9);
}

}  // namespace
}  // namespace hydroservo
