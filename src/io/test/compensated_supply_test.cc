// `[supply] kind = "pressure_compensated"`: the reader's keys, and the pump's laws against closed
// forms (dead-head balance, the displacement's first-order lag, the linearization).

#include <algorithm>
#include <cmath>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "io/scenario_file.h"
#include "io/scenario_toml.h"
#include "io/test/shut_valve_scenario.h"
#include "model/plant_jacobian.h"
#include "model/supply_unit.h"
#include "simulation/components.h"
#include "simulation/simulator.h"

namespace hydroservo {
namespace {

constexpr double kFullFlowM3S = 1.2e-5 * 157.08 / (2.0 * M_PI);  // the default D n / (2 pi)

// The shut-valve scenario fed by a compensated pump.
std::string ShutValve(const std::string& supply, const std::string& initial = "",
                      const std::string& kind = "pressure_compensated") {
  return ShutValveScenario(supply, initial, kind);
}

std::string ErrorOf(const std::string& text) {
  try {
    ParseScenario(text, "test.toml");
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

int LineOf(const std::string& text, const std::string& key) {
  const std::size_t at = text.find("\n" + key + " =");
  return 2 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'));
}

TEST(CompensatedSupply, DefaultsFollowTheSetPressure) {
  const Scenario s = ParseScenario(ShutValve(""), "test.toml");
  const SupplyPlantContext plant{10e6, 1.4e9, 0.0, 1e5};
  const PumpSupplyParameters r = Resolved(s.supply.pump, plant);
  ASSERT_TRUE(r.compensator.has_value());
  EXPECT_EQ(r.compensator->compensator_pressure_pa, 10e6);
  EXPECT_DOUBLE_EQ(r.compensator->compensator_range_pa, 0.5e6);
  EXPECT_EQ(r.compensator->compensator_time_constant_s, 0.0);
  EXPECT_DOUBLE_EQ(r.relief_cracking_pressure_pa, 11.5e6);  // p_set + dp_c + 10 % of p_set
  EXPECT_DOUBLE_EQ(r.accumulator_precharge_pa, 7e6);        // 70 % of p_set
  // Without a lag the displacement is no state.
  const std::unique_ptr<Plant> p = MakePlant(s);
  EXPECT_LT(p->StateIndex("pump_displacement_fraction"), 0);
  EXPECT_EQ(p->StateIndex("supply_pressure_pa") + 1, static_cast<int>(p->states().size()));
}

// Dead-headed (valve shut, relief above), the pump stands where its displacement flow meets the
// leakage: eps*(p) Q = (C_lp + C_es) p with eps* = 1 - (p - p_set) / dp_c, so
// p = Q (1 + p_set / dp_c) / (Q / dp_c + C_lp + C_es): the set pressure plus a fraction of the
// range (the compensated pump has no check valve's smoothing to shift it).
TEST(CompensatedSupply, DeadHeadedItSettlesWhereItsDisplacementFlowMeetsTheLeakage) {
  for (const char* lag : {"0.0", "0.002"}) {
    // 0.1 s: with the lag the loop rings (zeta near 0.2 at 1.4e3 rad/s) before it settles.
    std::string text = ShutValve(fmt::format(R"(compensator_pressure_pa = 10e6
compensator_range_pa = 1e6
compensator_time_constant_s = {}
pump_leakage_m3_per_s_pa = 1e-12
supply_leakage_m3_per_s_pa = 1e-12
relief_cracking_pressure_pa = 12e6
)",
                                             lag),
                                 "supply_pressure_pa = 0.0");
    text.replace(text.find("duration_s = 0.02"), 17, "duration_s = 0.1");
    const Scenario s = ParseScenario(text, "test.toml");
    const double closed_pa = kFullFlowM3S * (1.0 + 10.0) / (kFullFlowM3S / 1e6 + 2e-12);
    const double share = (closed_pa - 10e6) / 1e6;
    EXPECT_GT(share, 0.05);  // within K's exact band, well off its ends
    EXPECT_LT(share, 0.95);
    const SimulationResult run = Simulate(s);
    const auto p = run.signals.Column("supply_pressure_pa");
    EXPECT_NEAR(p.back(), closed_pa, 20.0) << lag;
    // The relief spills nothing; the pump delivers exactly the leakage.
    EXPECT_EQ(run.signals.Column("relief_flow_m3_s").back(), 0.0);
    EXPECT_NEAR(run.signals.Column("pump_flow_m3_s").back(), 1e-12 * p.back(), 1e-3 * 1e-5);
    // The static balance starts there.
    const std::unique_ptr<Plant> plant = MakePlant(s);
    EXPECT_NEAR(plant->supply()->StaticPressure([](double) { return 0.0; }), closed_pa, 20.0);
  }
}

// A vast supply volume holds p_s at p_set + dp_c / 2 (its drift over the run moves eps* by 1e-5):
// from full displacement the fraction follows eps(t) = 1/2 + 1/2 exp(-t / tau_c).
TEST(CompensatedSupply, TheDisplacementFollowsItsSetPointWithAFirstOrderLag) {
  const Scenario s = ParseScenario(ShutValve(R"(compensator_pressure_pa = 10e6
compensator_range_pa = 1e6
compensator_time_constant_s = 0.005
relief_cracking_pressure_pa = 12e6
supply_volume_m3 = 1e6
)",
                                             "supply_pressure_pa = 10.5e6\n"
                                             "pump_displacement_fraction = 1.0"),
                                   "test.toml");
  const SimulationResult run = Simulate(s);
  const auto t = run.signals.Column("t_s");
  const auto eps = run.signals.Column("pump_displacement_fraction");
  const auto q = run.signals.Column("pump_flow_m3_s");
  double worst = 0.0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    worst = std::max(worst, std::abs(eps[i] - (0.5 + 0.5 * std::exp(-t[i] / 0.005))));
    // The pump's flow is the lagging displacement's, less its leakage.
    const double expected = eps[i] * kFullFlowM3S - 1e-12 * 10.5e6;
    ASSERT_NEAR(q[i], expected, 1e-3 * expected);
  }
  EXPECT_LT(worst, 1e-4);
  EXPECT_LT(eps.back(), 0.51);  // four time constants: 0.5 + 0.5 exp(-4), not still near 1
}

// The linearization has the displacement as a state: d eps'/d eps = -1 / tau_c,
// d eps'/d p_s = -1 / (tau_c dp_c) in the compensator's band, d p_s'/d eps = Q / C (no
// accumulator).
TEST(CompensatedSupply, LinearizesWithTheDisplacementAsAState) {
  const Scenario s = ParseScenario(ShutValve(R"(compensator_pressure_pa = 10e6
compensator_range_pa = 1e6
compensator_time_constant_s = 0.01
relief_cracking_pressure_pa = 12e6
relief_time_constant_s = 0.002
)"),
                                   "test.toml");
  const std::unique_ptr<Plant> plant = MakePlant(s);
  const int ps = plant->StateIndex("supply_pressure_pa");
  const int pc = plant->StateIndex("relief_control_pressure_pa");
  const int e = plant->StateIndex("pump_displacement_fraction");
  ASSERT_EQ(pc, ps + 1);
  ASSERT_EQ(e, ps + 2);
  StateVector x{};  // the piston at rest mid-stroke, the chambers at tank, the spool centred
  x[static_cast<std::size_t>(ps)] = 10.3e6;
  x[static_cast<std::size_t>(pc)] = 10.3e6;
  x[static_cast<std::size_t>(e)] = 0.6;
  const PlantJacobian j = plant->Linearize(0.0, x, 0.0);
  EXPECT_NEAR(j.a(e, e), -100.0, 1e-9);
  EXPECT_NEAR(j.a(e, ps), -100.0 / 1e6, 1e-15);
  const double capacitance = 1e-4 / 1.4e9;
  // The check valve's smoothing scales the slope by (1 + q / sqrt(q^2 + d^2)) / 2: 1 - 1e-6 here.
  EXPECT_NEAR(j.a(ps, e), kFullFlowM3S / capacitance, 1e-5 * kFullFlowM3S / capacitance);
}

TEST(CompensatedSupply, WritesAndReadsBackItsKeys) {
  const Scenario s = ParseScenario(
      ShutValve("compensator_range_pa = 8e5\ncompensator_time_constant_s = 0.02\n"), "t.toml");
  const std::string written = ScenarioToToml(s);
  EXPECT_NE(written.find("kind = \"pressure_compensated\"\n"), std::string::npos);
  EXPECT_NE(written.find("compensator_range_pa = 8"), std::string::npos);
  EXPECT_NE(written.find("compensator_time_constant_s = 0.02\n"), std::string::npos);
  EXPECT_EQ(written.find("compensator_pressure_pa"), std::string::npos);  // follows the plant
  EXPECT_EQ(ScenarioToToml(ParseScenario(written, "again.toml")), written);
  // A fixed pump writes no compensator key.
  EXPECT_EQ(ScenarioToToml(ParseScenario(ShutValve("", "", "pump"), "t.toml")).find("compensator"),
            std::string::npos);
}

TEST(CompensatedSupply, RefusesBadKeysNamingThemAndTheirLine) {
  const auto at_line = [](const std::string& text, const std::string& key,
                          const std::string& what) {
    const std::string error = ErrorOf(text);
    EXPECT_EQ(error.rfind(fmt::format("test.toml:{}:", LineOf(text, key)), 0), 0u) << error;
    EXPECT_NE(error.find(what), std::string::npos) << error;
  };
  // Out of range, wrong type.
  at_line(ShutValve("compensator_range_pa = -1e5\n"), "compensator_range_pa",
          "compensator_range_pa = -100000 Pa violates the rule > 0");
  at_line(ShutValve("compensator_range_pa = 0.0\n"), "compensator_range_pa",
          "violates the rule > 0");
  at_line(ShutValve("compensator_time_constant_s = -0.01\n"), "compensator_time_constant_s",
          "violates the rule >= 0");
  at_line(ShutValve("compensator_pressure_pa = \"high\"\n"), "compensator_pressure_pa",
          "compensator_pressure_pa");
  at_line(ShutValve("compensator_pressure_pa = -1e5\n"), "compensator_pressure_pa",
          "must lie above the tank pressure");
  // The compensator's range past the relief's cracking pressure: at the compensator's line, or at
  // the relief's when the compensator's setting is the plant's default.
  at_line(ShutValve("relief_cracking_pressure_pa = 12e6\ncompensator_pressure_pa = 11.8e6\n"),
          "compensator_pressure_pa",
          "compensator_pressure_pa = 1.18e+07 + compensator_range_pa = 1.239e+07 Pa must not "
          "exceed the relief's cracking pressure relief_cracking_pressure_pa = 1.2e+07 Pa");
  at_line(ShutValve("relief_cracking_pressure_pa = 9e6\n"), "relief_cracking_pressure_pa",
          "must not exceed the relief's cracking pressure");
  // Keys of the other kinds.
  at_line(ShutValve("compensator_pressure_pa = 9e6\n", "", "pump"), "compensator_pressure_pa",
          "is a key of the pressure-compensated pump; this [supply] is kind = \"pump\": set kind "
          "= \"pressure_compensated\"");
  at_line(ShutValve("compensator_range_pa = 1e6\n", "", "constant"), "compensator_range_pa",
          "kind = \"constant\"");
  at_line(ShutValve("compensator_speed_rad_s = 1.0\n"), "compensator_speed_rad_s",
          "compensator_speed_rad_s");
  EXPECT_NE(ErrorOf(ShutValve("", "", "compensated")).find("allowed: constant"), std::string::npos);
  // The initial displacement is a fraction.
  std::string error;
  try {
    Simulate(ParseScenario(
        ShutValve("compensator_time_constant_s = 0.01\n", "pump_displacement_fraction = 1.5"),
        "test.toml"));
  } catch (const std::exception& e) {
    error = e.what();
  }
  EXPECT_NE(error.find("pump_displacement_fraction = 1.5 lies outside [0, 1]"), std::string::npos)
      << error;
}

}  // namespace
}  // namespace hydroservo
