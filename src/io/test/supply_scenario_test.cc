// `[supply]`: the reader and writer, and runs with a pump against DESIGN.md 2c's closed forms.

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "io/scenario_file.h"
#include "io/scenario_toml.h"
#include "io/test/shut_valve_scenario.h"
#include "model/supply_unit.h"
#include "simulation/components.h"
#include "simulation/simulator.h"

namespace hydroservo {
namespace {

std::string ShutValve(const std::string& supply, const std::string& initial = "") {
  return ShutValveScenario(supply, initial);
}

std::string ErrorOf(const std::string& text) {
  try {
    ParseScenario(text, "test.toml");
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(SupplyScenario, DeadHeadBuildUpFollowsTheClosedForm) {
  // Relief out of reach: p_s(t) = (Q_th / C_lp) (1 - exp(-t beta C_lp / V_s)).
  const Scenario s = ParseScenario(ShutValve(R"(relief_cracking_pressure_pa = 1e9
pump_leakage_m3_per_s_pa = 1e-11
supply_volume_m3 = 1e-4
supply_bulk_modulus_pa = 1.4e9
)",
                                             "supply_pressure_pa = 0.0"),
                                   "test.toml");
  const SimulationResult r = Simulate(s);
  const auto t = r.signals.Column("t_s");
  const auto p = r.signals.Column("supply_pressure_pa");
  const double q_th = 1.2e-5 * 157.08 / (2.0 * M_PI);
  double worst = 0.0;
  for (std::size_t i = 1; i < t.size(); ++i) {
    const double closed = (q_th / 1e-11) * (1.0 - std::exp(-t[i] * 1.4e9 * 1e-11 / 1e-4));
    worst = std::max(worst, std::abs(p[i] - closed) / closed);
  }
  EXPECT_LT(worst, 1e-5);
  EXPECT_GT(p.back(), 2e7);  // well into the exponential, not its linear start alone
  // The valve is shut: it draws nothing, the chambers stay at tank.
  for (double q : r.signals.Column("valve_supply_flow_m3_s")) EXPECT_EQ(q, 0.0);
}

// The root of Q_pump(p) = Q_rv(p), by a bisection of the test's own.
double ReliefRoot(const SupplyUnit& u) {
  double low = 0.0, high = 1e9;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (low + high);
    (u.PumpFlow(mid) > u.ReliefFlow(mid, mid) ? low : high) = mid;
  }
  return 0.5 * (low + high);
}

TEST(SupplyScenario, SettlesAtTheSteadyReliefPressureAndStartsThereByDefault) {
  const Scenario from_zero = ParseScenario(ShutValve("", "supply_pressure_pa = 0.0"), "t.toml");
  const std::unique_ptr<Plant> plant = MakePlant(from_zero);
  ASSERT_NE(plant->supply(), nullptr);
  const double root_pa = ReliefRoot(*plant->supply());
  const SimulationResult settled_run = Simulate(from_zero);  // Column is a view into it
  const auto settled = settled_run.signals.Column("supply_pressure_pa");
  EXPECT_NEAR(settled.back(), root_pa, 1e-6 * root_pa);

  const Scenario balanced = ParseScenario(ShutValve(""), "t.toml");
  const SimulationResult balanced_run = Simulate(balanced);
  const auto start = balanced_run.signals.Column("supply_pressure_pa");
  EXPECT_NEAR(start.front(), root_pa, 1e-9 * root_pa);
  EXPECT_NEAR(start.back(), root_pa, 1e-6 * root_pa);
}

TEST(SupplyScenario, ConstantKindIsTodaysRunBitForBit) {
  const std::string path = std::string(HYDROSERVO_EXAMPLES_DIR) + "/press_single_rod.toml";
  const Scenario plain = LoadScenario(path);
  const Scenario constant =
      ParseScenario(ReadScenarioText(path) + "\n[supply]\nkind = \"constant\"\n", path);
  const SignalLog a = Simulate(plain).signals, b = Simulate(constant).signals;
  ASSERT_EQ(a.names(), b.names());
  for (std::size_t c = 0; c < a.names().size(); ++c) {
    const auto x = a.Column(static_cast<int>(c)), y = b.Column(static_cast<int>(c));
    ASSERT_EQ(x.size(), y.size());
    for (std::size_t i = 0; i < x.size(); ++i)  // bits: the press cycle's reference is NaN
      ASSERT_EQ(std::bit_cast<std::uint64_t>(x[i]), std::bit_cast<std::uint64_t>(y[i]))
          << a.names()[c];
  }
  EXPECT_EQ(ScenarioToToml(plain), ScenarioToToml(constant));  // the writer adds no [supply]
}

TEST(SupplyScenario, AVastSupplyVolumeReproducesTheConstantSupply) {
  const std::string path = std::string(HYDROSERVO_EXAMPLES_DIR) + "/press_single_rod.toml";
  const std::string text = ReadScenarioText(path);
  const Scenario constant = LoadScenario(path);
  // 1e3 m^3 of oil: the pump's 0.3 L/s moves p_s by beta Q t / V_s = 1.3 kPa over the cycle.
  std::string pumped = text;
  pumped.insert(pumped.find('\n', pumped.find("[initial]")) + 1, "supply_pressure_pa = 10e6\n");
  pumped += "\n[supply]\nkind = \"pump\"\nsupply_volume_m3 = 1e3\n";
  const Scenario pump = ParseScenario(pumped, path);
  const SignalLog a = Simulate(constant).signals, b = Simulate(pump).signals;
  const auto xa = a.Column("position_m"), xb = b.Column("position_m");
  const auto fa = a.Column("piston_force_n"), fb = b.Column("piston_force_n");
  ASSERT_EQ(xa.size(), xb.size());
  double dx = 0.0, df = 0.0;
  for (std::size_t i = 0; i < xa.size(); ++i) {
    dx = std::max(dx, std::abs(xa[i] - xb[i]));
    df = std::max(df, std::abs(fa[i] - fb[i]));
  }
  EXPECT_LT(dx, 1e-5);  // m, of a 95 mm approach
  // N, of a 5 kN press: ten of the transducers' 2.47 N steps, which a 1e-4 shift of the flows
  // moves a sample across now and then, changing that sample's command.
  EXPECT_LT(df, 25.0);
  for (double p : b.Column("supply_pressure_pa")) EXPECT_NEAR(p, 10e6, 2e3);
}

TEST(SupplyScenario, TheValveDrawsExactlyTheEdgeFlowsTheChambersReceive) {
  const std::string path = std::string(HYDROSERVO_EXAMPLES_DIR) + "/press_single_rod.toml";
  const Scenario s = ParseScenario(ReadScenarioText(path) + R"(
[supply]
kind = "pump"
accumulator_volume_m3 = 0.32e-3
accumulator_precharge_pa = 7e6
)",
                                   path);
  const SignalLog log = Simulate(s).signals;
  const auto draw = log.Column("valve_supply_flow_m3_s");
  const auto pa = log.Column("q_pa_m3_s"), pb = log.Column("q_pb_m3_s");
  for (std::size_t i = 0; i < draw.size(); ++i) ASSERT_EQ(draw[i], pa[i] + pb[i]);
  // The oil the node received equals what it stores: int (Q_pump - Q_rv - Q_P) dt (trapezoid on
  // the output grid) against V_s / beta (p_end - p_0) + V_L(p_end) - V_L(p_0).
  const auto t = log.Column("t_s"), q_pump = log.Column("pump_flow_m3_s");
  const auto q_rv = log.Column("relief_flow_m3_s"), p = log.Column("supply_pressure_pa");
  const auto oil = log.Column("accumulator_oil_volume_m3");
  double received = 0.0;
  for (std::size_t i = 1; i < t.size(); ++i) {
    const double a = q_pump[i - 1] - q_rv[i - 1] - draw[i - 1];
    const double b = q_pump[i] - q_rv[i] - draw[i];
    received += 0.5 * (a + b) * (t[i] - t[i - 1]);
  }
  const double stored = 1e-4 / 1.4e9 * (p.back() - p.front()) + oil.back() - oil.front();
  const double pumped = 1.2e-5 * 157.08 / (2.0 * M_PI) * t.back();
  EXPECT_NEAR(received, stored, 1e-4 * pumped);
}

TEST(SupplyScenario, WritesAndReadsBackTheKeysItWasGiven) {
  const std::string text = ShutValve(R"(pump_speed_rad_s = 100.0
relief_time_constant_s = 0.002
accumulator_volume_m3 = 1e-3
accumulator_precharge_pa = 6e6
)");
  const Scenario s = ParseScenario(text, "t.toml");
  const std::string written = ScenarioToToml(s);
  EXPECT_NE(written.find("[supply]\nkind = \"pump\"\npump_displacement_m3_per_rev = 1.2e-05\n"
                         "pump_speed_rad_s = 100.0\n"),
            std::string::npos);
  EXPECT_NE(written.find("relief_time_constant_s = 0.002\n"), std::string::npos);
  // A default that follows the plant is not frozen into the file.
  EXPECT_EQ(written.find("relief_cracking_pressure_pa"), std::string::npos);
  EXPECT_EQ(ScenarioToToml(ParseScenario(written, "again.toml")), written);
  // The lag's state follows p_s and names itself.
  const std::unique_ptr<Plant> plant = MakePlant(s);
  EXPECT_EQ(plant->StateIndex("relief_control_pressure_pa"),
            plant->StateIndex("supply_pressure_pa") + 1);
  EXPECT_GE(plant->SignalIndex("accumulator_oil_volume_m3"), 0);
}

// A 0.18 L/min pump beside the default leakage (a new user tried one): its leakage, not the relief,
// sets the supply (3 MPa with the valve shut, the relief at 10 MPa). Warned of; a pump that reaches
// its relief is not.
TEST(SupplyScenario, APumpWhoseLeakageTakesItsFlowIsWarnedOf) {
  const auto leaks = [](const std::vector<std::string>& warnings) {
    for (const std::string& w : warnings)
      if (w.find(
              "its leakage, not the relief, sets the supply, at most P_t + Q / C_lp = 3e+06 Pa") !=
          std::string::npos)
        return true;
    return false;
  };
  EXPECT_TRUE(
      leaks(RunWarnings(ParseScenario(ShutValve("pump_speed_rad_s = 1.5708\n"), "test.toml"))));
  EXPECT_FALSE(leaks(RunWarnings(ParseScenario(ShutValve(""), "test.toml"))));
}

// The line of `key` in `text`, 1-based.
int LineOf(const std::string& text, const std::string& key) {
  const std::size_t at = text.find("\n" + key + " =");
  return 2 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'));
}

TEST(SupplyScenario, ACrossKeyErrorNamesTheLineOfItsKey) {
  // The precharge's message names the cracking pressure too, which comes first in the file.
  const std::string text = ShutValve(R"(relief_cracking_pressure_pa = 8e6
accumulator_volume_m3 = 1e-3
accumulator_precharge_pa = 9e6
)");
  const std::string error = ErrorOf(text);
  EXPECT_EQ(error.rfind(fmt::format("test.toml:{}:", LineOf(text, "accumulator_precharge_pa")), 0),
            0u)
      << error;
  EXPECT_NE(error.find("[supply] accumulator_precharge_pa = 9e+06 must lie below the relief's "
                       "cracking pressure relief_cracking_pressure_pa = 8e+06 Pa"),
            std::string::npos)
      << error;
}

// With P_t != 0 the relief opens from its gauge cracking pressure, K((p_s - p_crack) / dp_ov),
// not from p_s - P_t - p_crack: the settled p_s is the root of the code's law, found here by a
// bisection of the test's own, and lies dp_ov P_t / (p_crack - P_t)-ish away from the other law's.
TEST(SupplyScenario, WithATankPressureTheReliefOpensFromItsGaugeCrackingPressure) {
  const double tank_pa = 1e6, crack_pa = 10e6, full_m3_s = 2.0 * 1.2e-5 * 157.08 / (2.0 * M_PI);
  const double override_pa = 0.1 * (crack_pa - tank_pa);  // the default: 10 % of the rise
  std::string text = ShutValve("", "supply_pressure_pa = 1e6");
  const std::string plant_kind = "kind = \"two_chamber\"\n";
  text.insert(text.find(plant_kind) + plant_kind.size(),
              "tank_pressure_pa = 1e6\nsupply_pressure_pa = 10e6\n");
  const SimulationResult run = Simulate(ParseScenario(text, "test.toml"));
  const double settled_pa = run.signals.Column("supply_pressure_pa").back();
  const auto root = [&](double opening_offset_pa) {
    const double q_th = 1.2e-5 * 157.08 / (2.0 * M_PI), d = 1e-3 * q_th;
    const double gain = full_m3_s / std::sqrt(crack_pa + override_pa - tank_pa);
    const auto net = [&](double p) {
      const double q = q_th - 1e-12 * (p - tank_pa);
      const double pump = 0.5 * (q + std::sqrt(q * q + d * d));
      const double z = (p - opening_offset_pa - crack_pa) / override_pa;
      const double drop = p - tank_pa;
      return pump - std::clamp(z, 0.0, 1.0) * gain * drop / std::pow(drop * drop + 1e10, 0.25);
    };
    double low = crack_pa, high = crack_pa + tank_pa + override_pa;
    for (int i = 0; i < 200; ++i) (net(0.5 * (low + high)) > 0.0 ? low : high) = 0.5 * (low + high);
    const double z = (low - opening_offset_pa - crack_pa) / override_pa;
    EXPECT_TRUE(z > 2.0 * kClampBlend && z < 1.0 - 2.0 * kClampBlend) << z;  // K exact there
    return low;
  };
  EXPECT_NEAR(settled_pa, root(0.0), 1e-6 * settled_pa);
  EXPECT_GT(std::abs(settled_pa - root(tank_pa)), 0.5 * tank_pa);  // the other law's root
}

TEST(SupplyScenario, RefusesBadKeysNamingThem) {
  EXPECT_NE(ErrorOf(ShutValve("relief_cracking_pressure_pa = -1e5\n"))
                .find("relief_cracking_pressure_pa"),
            std::string::npos);
  EXPECT_NE(ErrorOf(ShutValve("accumulator_volume_m3 = 1e-3\naccumulator_precharge_pa = 2e7\n"))
                .find("accumulator_precharge_pa = 2e+07 must lie below"),
            std::string::npos);
  EXPECT_NE(ErrorOf(ShutValve("accumulator_volume_m3 = 1e-3\naccumulator_dead_volume_m3 = 2e-3\n"))
                .find("accumulator_dead_volume_m3"),
            std::string::npos);
  EXPECT_NE(ErrorOf(ShutValve("supply_volume_m3 = -1.0\n")).find("supply_volume_m3 = -1"),
            std::string::npos);
  // A relief too small for the pump lets the supply rise past cracking plus override.
  EXPECT_NE(ErrorOf(ShutValve("relief_full_flow_m3_per_s = 2e-5\n"))
                .find("relief_full_flow_m3_per_s = 2e-05 must be at least the pump's "
                      "displacement flow"),
            std::string::npos);
  EXPECT_NE(ErrorOf(ShutValve("pump_speed_rpm = 1500.0\n")).find("pump_speed_rpm"),
            std::string::npos);
  const std::string constant = R"(
[supply]
kind = "constant"
supply_volume_m3 = 1e-4
)";
  EXPECT_NE(ErrorOf(constant).find("set kind = \"pump\""), std::string::npos);
  EXPECT_NE(ErrorOf("[supply]\nkind = \"tank\"\n").find("allowed: constant"), std::string::npos);
}

}  // namespace
}  // namespace hydroservo
