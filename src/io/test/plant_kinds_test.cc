// Every plant kind of the registry walked through its descriptor: the reader and the writer keep
// each key, the derived rows hold the kind's own figures, and keys that are not the kind's are
// refused naming it.

#include "model/plant_kinds.h"

#include <cmath>
#include <map>
#include <string>

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "io/scenario_file.h"
#include "io/scenario_toml.h"
#include "io/test/scenario_error_of.h"
#include "model/derived.h"
#include "model/plant_description.h"
#include "model/two_chamber_derived.h"

namespace hydroservo {
namespace {

using ::testing::HasSubstr;

template <class K>
typename K::Options DefaultsOf() {
  const std::vector<std::string> sets = K::SetNames();
  return K::FromSet(sets.empty() ? "" : sets.front());
}

template <class K>
const typename K::Parameters& ParametersIn(const Scenario& s) {
  return K::ParametersOf(std::get<typename K::Options>(s.plant));
}

// A value beside v that its rule admits: a thousandth above, or a small positive one for 0.
double Nudged(double v) { return v == 0.0 ? 1e-9 : v * (1.0 + 1.0 / 1024.0); }

TEST(PlantKinds, EveryKeyOfEveryKindReadsAndWritesBack) {
  ForEachPlantKind([](auto kind) {
    using K = decltype(kind);
    const auto defaults = K::ParametersOf(DefaultsOf<K>());
    for (const auto& info : K::Table()) {
      const double value = Nudged(defaults.*info.member);
      const Scenario s = ParseScenario(
          fmt::format("[plant]\nkind = \"{}\"\n{} = {:.17g}\n", K::kName, info.key, value),
          "s.toml");
      ASSERT_EQ(PlantKindName(s.plant), K::kName);
      // The key read lands on its own member alone.
      for (const auto& other : K::Table())
        EXPECT_EQ(ParametersIn<K>(s).*other.member,
                  other.key == info.key ? value : defaults.*other.member)
            << K::kName << " " << info.key << " -> " << other.key;
      // The writer spells out every key; its text reads back to the same values.
      const Scenario back = ParseScenario(ScenarioToToml(s), "back.toml");
      for (const auto& other : K::Table())
        EXPECT_EQ(ParametersIn<K>(back).*other.member, ParametersIn<K>(s).*other.member)
            << K::kName << " " << other.key;
    }
  });
}

TEST(PlantKinds, UnknownAndOtherKindsKeysAreRefusedNamingTheKind) {
  ForEachPlantKind([](auto kind) {
    using K = decltype(kind);
    const std::string unknown =
        ErrorOf(fmt::format("[plant]\nkind = \"{}\"\nbogus_key_m = 1.0\n", K::kName));
    EXPECT_THAT(unknown, HasSubstr("unknown key \"bogus_key_m\" in [plant]")) << K::kName;
    for (const auto& info : K::Table()) EXPECT_THAT(unknown, HasSubstr(info.key)) << K::kName;
    EXPECT_THAT(unknown, HasSubstr(fmt::format("(the keys of kind = \"{}\")", K::kName)));
    ForEachPlantKind([](auto other) {
      using O = decltype(other);
      if constexpr (!std::is_same_v<O, K>) {
        for (const auto& info : O::Table()) {
          bool shared = false;
          for (const auto& own : K::Table()) shared = shared || own.key == info.key;
          if (shared) continue;
          EXPECT_THAT(
              ErrorOf(fmt::format("[plant]\nkind = \"{}\"\n{} = 1.0\n", K::kName, info.key)),
              HasSubstr(fmt::format("{}: is a key of the {} plant; this [plant] is kind = \"{}\"",
                                    info.key, O::kName, K::kName)));
        }
      }
    });
  });
  const std::string kinds = ErrorOf("[plant]\nkind = \"nope\"\n");
  ForEachPlantKind([&kinds](auto kind) {
    using K = decltype(kind);
    EXPECT_THAT(kinds, HasSubstr(fmt::format("{} ({})", K::kName, K::kSummary)));
  });
}

// Rows by key, every value finite.
std::map<std::string, double> Rows(const PlantOptions& plant, const ValveOperatingPoint& at = {}) {
  std::map<std::string, double> out;
  for (const DerivedSection& section : DescribePlant(plant, at).derived) {
    for (const DerivedRow& r : section.inputs) out[r.key] = r.value;
    for (const DerivedRow& r : section.rows) {
      EXPECT_TRUE(std::isfinite(r.value)) << r.key;
      EXPECT_FALSE(r.unit.empty()) << r.key;
      out[r.key] = r.value;
    }
  }
  return out;
}

TEST(PlantKinds, EveryKindsDerivedRowsAreFinite) {
  ForEachPlantKind([](auto kind) {
    using K = decltype(kind);
    const PlantOptions plant = DefaultsOf<K>();
    EXPECT_FALSE(Rows(plant).empty()) << K::kName;
    const PlantDescription d = DescribePlant(plant);
    EXPECT_EQ(d.kind, K::kName);
    EXPECT_EQ(d.parameters.size(), K::Table().size());
  });
}

// RangesOf reads the options as the built plant's ranges() does: each of the four values moved
// off its default (and off the others') must come back from the plant the options make.
TEST(PlantKinds, RangesOfEveryKindAreItsBuiltPlantsRanges) {
  ForEachPlantKind([](auto kind) {
    using K = decltype(kind);
    typename K::Options o = DefaultsOf<K>();
    auto& p = K::ParametersOf(o);
    p.half_stroke_m *= 1.25;
    p.supply_pressure_pa *= 1.5;
    p.max_command_v *= 0.75;
    p.max_spool_position_m *= 1.125;
    const PlantOptions plant = o;
    const PlantRanges built = MakePlant(plant)->ranges();
    const PlantRanges read = RangesOf(plant);
    EXPECT_EQ(read.half_stroke_m, built.half_stroke_m) << K::kName;
    EXPECT_EQ(read.supply_pressure_pa, built.supply_pressure_pa) << K::kName;
    EXPECT_EQ(read.max_command_v, built.max_command_v) << K::kName;
    EXPECT_EQ(read.max_spool_position_m, built.max_spool_position_m) << K::kName;
    EXPECT_EQ(read.half_stroke_m, p.half_stroke_m) << K::kName;
  });
}

TEST(PlantKinds, LoadPressureRowsAreSection52sFigures) {
  const PlantParameters p = ParameterSet("paper-table1");
  auto rows = Rows(p, {1e-4, 1e6});
  const DerivedQuantities d = Derive(p);
  const BlockedPiston b = SolveBlockedPiston(p);
  const ValveCoefficients v = LinearizeValve(p, 1e-4, 1e6);
  EXPECT_EQ(rows.size(), 14u);
  EXPECT_EQ(rows["c0"], d.c0);
  EXPECT_EQ(rows["gamma"], d.gamma);
  EXPECT_EQ(rows["alpha"], d.alpha);
  EXPECT_EQ(rows["beta"], d.beta);
  EXPECT_EQ(rows["max_flow_m3_s"], d.max_flow_m3_s);
  EXPECT_EQ(rows["no_load_speed_m_s"], d.no_load_speed_m_s);
  EXPECT_EQ(rows["blocked_piston_load_pressure_pa"], b.load_pressure_pa);
  EXPECT_EQ(rows["flow_gain_m2_s"], v.flow_gain_m2_s);
  EXPECT_EQ(rows["flow_pressure_coefficient_m3_per_s_pa"], v.flow_pressure_m3_per_s_pa);
  EXPECT_EQ(rows["spool_position_m"], 1e-4);
  EXPECT_EQ(rows["load_pressure_pa"], 1e6);
  // From the parameters by the textbook formulas.
  const double a = p.piston_area_m2;
  EXPECT_DOUBLE_EQ(rows["hydraulic_natural_frequency_rad_s"],
                   std::sqrt(4.0 * p.bulk_modulus_pa * a * a / (p.total_volume_m3 * p.mass_kg)));
  EXPECT_DOUBLE_EQ(rows["stall_force_n"], p.supply_pressure_pa * a);
  EXPECT_DOUBLE_EQ(rows["blocked_piston_force_n"], a * b.load_pressure_pa);
  EXPECT_DOUBLE_EQ(rows["no_load_speed_m_s"], rows["max_flow_m3_s"] / a);
}

TEST(PlantKinds, TwoChamberRowsAreItsOwnFigures) {
  TwoChamberOptions o;
  o.parameters.lap_pa_m = 2e-5;  // an underlap: a null leakage to report
  o.parameters.lap_bt_m = 2e-5;
  o.parameters.tank_pressure_pa = 2e5;
  auto rows = Rows(o);
  const TwoChamberParameters& p = o.parameters;
  const TwoChamberDerived d = DeriveTwoChamber(p);
  EXPECT_EQ(rows.size(), 12u);
  EXPECT_EQ(rows["extend_speed_m_s"], d.extend_speed_m_s);
  EXPECT_EQ(rows["retract_speed_m_s"], d.retract_speed_m_s);
  EXPECT_EQ(rows["null_leakage_m3_s"], NullLeakageFlow(p));
  EXPECT_GT(rows["null_leakage_m3_s"], 0.0);
  const BlockedChambers extend = SolveBlockedChambers(p, p.max_spool_position_m);
  EXPECT_EQ(rows["blocked_extend_cap_pressure_pa"], extend.cap_pressure_pa);
  EXPECT_EQ(rows["blocked_retract_force_n"],
            SolveBlockedChambers(p, -p.max_spool_position_m).piston_force_n);
  // The force balance of the blocked piston, and the stall forces from the areas.
  EXPECT_DOUBLE_EQ(rows["blocked_extend_force_n"],
                   p.cap_area_m2 * rows["blocked_extend_cap_pressure_pa"] -
                       p.rod_side_area_m2 * rows["blocked_extend_rod_pressure_pa"]);
  EXPECT_DOUBLE_EQ(rows["extend_stall_force_n"],
                   p.cap_area_m2 * p.supply_pressure_pa - p.rod_side_area_m2 * p.tank_pressure_pa);
  EXPECT_DOUBLE_EQ(rows["retract_stall_force_n"],
                   p.rod_side_area_m2 * p.supply_pressure_pa - p.cap_area_m2 * p.tank_pressure_pa);
  // The closed-form minimum of w_h against a search of the stroke on a fine grid.
  double grid_min = INFINITY;
  for (int i = -10000; i <= 10000; ++i)
    grid_min = std::min(grid_min, HydraulicFrequencyRadS(p, p.half_stroke_m * i / 10000.0));
  EXPECT_LE(rows["hydraulic_natural_frequency_min_rad_s"], grid_min * (1.0 + 1e-12));
  EXPECT_NEAR(rows["hydraulic_natural_frequency_min_rad_s"], grid_min, 1e-6 * grid_min);
  EXPECT_NEAR(HydraulicFrequencyRadS(p, rows["hydraulic_natural_frequency_min_at_m"]),
              rows["hydraulic_natural_frequency_min_rad_s"], 1e-12 * grid_min);
  EXPECT_EQ(rows["hydraulic_natural_frequency_mid_stroke_rad_s"], HydraulicFrequencyRadS(p, 0.0));
}

TEST(PlantKinds, PlantFromSetNamesWhatIsAllowed) {
  std::string source;
  EXPECT_EQ(PlantKindName(PlantFromSet("two_chamber", "", source)), "two_chamber");
  EXPECT_EQ(source, "defaults");
  EXPECT_EQ(std::get<PlantParameters>(PlantFromSet("load_pressure", "", source)).bulk_modulus_pa,
            ParameterSet("paper-5.2").bulk_modulus_pa);
  EXPECT_EQ(source, "set paper-5.2");
  EXPECT_THROW(PlantFromSet("two_chamber", "paper-5.2", source), std::invalid_argument);
  try {
    PlantFromSet("three_chamber", "", source);
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("allowed: load_pressure (the paper's symmetric plant), "
                                    "two_chamber (a single- or double-rod cylinder)"));
  }
}

}  // namespace
}  // namespace hydroservo
