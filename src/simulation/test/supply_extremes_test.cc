// A pump run's supply extremes and its accumulator's bounds, on the example press.

#include "simulation/supply_extremes.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "io/scenario_file.h"
#include "model/supply_unit.h"
#include "simulation/result_warnings.h"
#include "simulation/simulator.h"

namespace hydroservo {
namespace {

bool Warns(const std::vector<std::string>& warnings, const std::string& start) {
  return std::any_of(warnings.begin(), warnings.end(),
                     [&](const std::string& w) { return w.starts_with(start); });
}

std::string PumpExample() {
  return ReadScenarioText(std::string(HYDROSERVO_EXAMPLES_DIR) + "/press_with_pump.toml");
}

TEST(SupplyExtremes, AConstantSupplyHasNone) {
  const Scenario s = LoadScenario(std::string(HYDROSERVO_EXAMPLES_DIR) + "/press_single_rod.toml");
  EXPECT_FALSE(ComputeSupplyExtremes(s, Simulate(s).signals).has_value());
}

// The example's 0.32 L accumulator carries the approach (p_s no lower than 8 MPa, above the
// 7 MPa precharge); a 0.05 L one runs empty, and it does where p_s crosses the pressure at which
// the bounded oil volume V_C K(V_L*(p) / V_C) is 0.1 % of V_C: a hair below p_0.
TEST(SupplyExtremes, AnAccumulatorThatRunsEmptyIsWarnedOfWherePsMeetsItsPrecharge) {
  const Scenario ample = ParseScenario(PumpExample(), "pump.toml");
  const SimulationResult ample_run = Simulate(ample);
  const std::optional<SupplyExtremes> a = ComputeSupplyExtremes(ample, ample_run.signals);
  ASSERT_TRUE(a.has_value());
  const auto p = ample_run.signals.Column("supply_pressure_pa");
  EXPECT_EQ(a->min_pa, *std::min_element(p.begin(), p.end()));
  EXPECT_EQ(a->peak_pa, *std::max_element(p.begin(), p.end()));
  EXPECT_GT(a->min_pa, 8e6);
  EXPECT_FALSE(a->accumulator_empty.has_value());
  EXPECT_FALSE(Warns(ResultWarnings(ample, ample_run), "the accumulator ran empty"));

  std::string text = PumpExample();
  const std::string volume = "accumulator_volume_m3 = 0.32e-3";
  text.replace(text.find(volume), volume.size(), "accumulator_volume_m3 = 0.05e-3");
  const Scenario small = ParseScenario(text, "pump.toml");
  const SimulationResult run = Simulate(small);
  const std::optional<SupplyExtremes> e = ComputeSupplyExtremes(small, run.signals);
  ASSERT_TRUE(e.has_value());
  ASSERT_TRUE(e->accumulator_empty.has_value());
  EXPECT_GT(e->accumulator_empty->total_s, 0.0);
  EXPECT_TRUE(Warns(ResultWarnings(small, run), "the accumulator ran empty at "));
  const auto t = run.signals.Column("t_s");
  const auto ps = run.signals.Column("supply_pressure_pa");
  const std::size_t i = static_cast<std::size_t>(
      std::find(t.begin(), t.end(), e->accumulator_empty->first_s) - t.begin());
  // V_L = V_C K(z), z = V_L*(p) / V_C: K(z) = (z + e)^2 / (4 e) = 1e-3 at z = sqrt(4e-3 e) - e.
  const double usable = 0.05e-3 * (1.0 - 0.005), pa = 101325.0;
  const double z = std::sqrt(4e-3 * kClampBlend) - kClampBlend;
  const double bound_pa = (7e6 + pa) / std::pow(1.0 - z * usable / 0.05e-3, 1.4) - pa;
  EXPECT_LE(ps[i], bound_pa);      // at or past the bound at the first sample there
  EXPECT_GT(ps[i - 1], bound_pa);  // and not before it
  EXPECT_LT(e->min_pa, 7e6);       // empty, only the pump holds p_s: below the precharge
  EXPECT_FALSE(e->accumulator_full.has_value());
}

}  // namespace
}  // namespace hydroservo
