// Several forces on the piston, `[[external_force]]` (issue 27 section 3): summed, written back
// as they were given, and an empty one refused naming the key.

#include <string>
#include <vector>

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "io/scenario_file.h"
#include "io/scenario_toml.h"
#include "io/test/scenario_error_of.h"
#include "simulation/simulator.h"

namespace hydroservo {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

// The two-chamber plant tracking a sine under the forces `forces` (TOML tables).
Scenario Tracking(const std::string& forces) {
  return ParseScenario(fmt::format(R"([plant]
kind = "two_chamber"
{}
[controller]
kind = "pid_microcontroller"
[reference]
kind = "sine"
amplitude_m = 0.01
frequency_hz = 2
[simulation]
duration_s = 0.3
)",
                                   forces),
                       "forces.toml");
}

std::vector<double> Positions(const SimulationResult& r) {
  const auto x = r.signals.Column("position_m");
  return {x.begin(), x.end()};
}

const ExternalForces& ForcesOf(const Scenario& s) {
  return std::get<TwoChamberOptions>(s.plant).external_force;
}

TEST(ExternalForces, TwoConstantsActAsOneOfTheirSum) {
  const SimulationResult two = Simulate(Tracking(R"([[external_force]]
kind = "constant"
force_n = 1000.0
[[external_force]]
kind = "constant"
force_n = 2000.0
)"));
  const SimulationResult one =
      Simulate(Tracking("[external_force]\nkind = \"constant\"\nforce_n = 3000.0\n"));
  // 1000 + 2000 is 3000 exactly: the same right-hand side, bit for bit.
  EXPECT_EQ(Positions(two), Positions(one));
  EXPECT_EQ(two.signals.Column("external_force_n").back(), 3000.0);
  // Without the second term the run differs: the sum is what acts.
  const SimulationResult first =
      Simulate(Tracking("[external_force]\nkind = \"constant\"\nforce_n = 1000.0\n"));
  EXPECT_NE(Positions(first), Positions(one));
}

TEST(ExternalForces, ConstantPlusTableActsAsTheShiftedTable) {
  const SimulationResult two = Simulate(Tracking(R"([[external_force]]
kind = "constant"
force_n = 500.0
[[external_force]]
kind = "table"
times_s = [0.0, 0.1, 0.3]
forces_n = [0.0, 1500.0, 0.0]
)"));
  const SimulationResult one =
      Simulate(Tracking("[external_force]\nkind = \"table\"\ntimes_s = [0.0, 0.1, 0.3]\n"
                        "forces_n = [500.0, 2000.0, 500.0]\n"));
  const std::vector<double> a = Positions(two), b = Positions(one);
  ASSERT_EQ(a.size(), b.size());
  // The same force up to the interpolation's rounding (a few ulps of 2000 N).
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i], b[i], 1e-9) << i;
  const auto f = two.signals.Column("external_force_n");
  EXPECT_NEAR(f[100], 2000.0, 1e-9);  // t = 0.1 s
}

TEST(ExternalForces, WriterKeepsOneTableOrSeveral) {
  const Scenario several = Tracking(R"([[external_force]]
kind = "constant"
force_n = 196.2
[[external_force]]
kind = "workpiece"
workpiece_position_m = 0.05
)");
  ASSERT_EQ(ForcesOf(several).terms.size(), 2u);
  const std::string text = ScenarioToToml(several);
  EXPECT_THAT(text, HasSubstr("[[external_force]]\nkind = \"constant\"\nforce_n = 196.2\n"));
  EXPECT_THAT(text, HasSubstr("[[external_force]]\nkind = \"workpiece\"\n"));
  const Scenario back = ParseScenario(text, "back.toml");
  ASSERT_EQ(ForcesOf(back).terms.size(), 2u);
  EXPECT_EQ(ForcesOf(back).terms[0].force_n, 196.2);
  EXPECT_EQ(ForcesOf(back).terms[1].kind, ExternalForceKind::kWorkpiece);
  EXPECT_EQ(ForcesOf(back).terms[1].workpiece_position_m, 0.05);
  ASSERT_NE(ForcesOf(back).workpiece(), nullptr);

  const std::string single =
      ScenarioToToml(Tracking("[external_force]\nkind = \"constant\"\nforce_n = 10.0\n"));
  EXPECT_THAT(single, HasSubstr("\n[external_force]\n"));
  EXPECT_THAT(single, Not(HasSubstr("[[external_force]]")));
}

TEST(ExternalForces, EmptyAndBadTermsAreRefusedNamingTheKey) {
  const std::string plant = "[plant]\nkind = \"two_chamber\"\n";
  EXPECT_THAT(ErrorOf(plant + "[[external_force]]\nkind = \"constant\"\nforce_n = 1.0\n"
                              "[[external_force]]\n"),
              HasSubstr("[[external_force]] number 2 holds no key"));
  EXPECT_THAT(ErrorOf("external_force = []\n" + plant),
              HasSubstr("external_force: is an empty array"));
  EXPECT_THAT(ErrorOf(plant + "[[external_force]]\nkind = \"constant\"\nforce_n = 1.0\n"
                              "[[external_force]]\nkind = \"spring\"\n"),
              HasSubstr("[external_force[2]] kind"));
  EXPECT_THAT(ErrorOf("[[external_force]]\nkind = \"constant\"\nforce_n = 1.0\n"),
              HasSubstr("external_force: acts on the piston"));
}

}  // namespace
}  // namespace hydroservo
