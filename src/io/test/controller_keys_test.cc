// Every controller kind's key table against the scenario reader and writer: each key the table
// lists is read, written and read back with the value it was given, and a key outside the table
// is refused, naming the kind's keys.

#include "simulation/controller_keys.h"

#include <cstdlib>
#include <set>

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "io/scenario_file.h"
#include "io/scenario_toml.h"
#include "simulation/controller_descriptors.h"

namespace hydroservo {
namespace {

// The file's tables but [controller]; press_cycle needs the example press's two-chamber plant and
// transducers, open_loop a [command] and no [sensor].
std::string OtherTables(const std::string& kind) {
  if (kind != "press_cycle")
    return kind == "open_loop" ? "[command]\nkind = \"step\"\nfinal_v = 1.0\n" : "";
  const std::string text =
      ScenarioToToml(LoadScenario(std::string(HYDROSERVO_EXAMPLES_DIR) + "/press_single_rod.toml"));
  const std::size_t begin = text.find("[controller]\n");
  const std::size_t end = text.find("\n[", begin);
  return text.substr(0, begin) + text.substr(end + 1);
}

// A value the key admits other than its default: a default's 0.8 (1e-3 for 0), one more for a
// count. nullopt for a name or a switch, whose values the reader checks against other keys.
std::optional<std::string> OtherValue(const ControllerKeyDoc& k) {
  if (k.rule.starts_with("whole")) return std::to_string(std::atoi(k.default_value.c_str()) + 1);
  if (k.rule != "> 0" && k.rule != ">= 0" && k.rule != "finite") return std::nullopt;
  const double v = std::stod(k.default_value);
  return fmt::format("{}", v == 0.0 ? 1e-3 : 0.8 * v);
}

std::string ControllerTable(const ControllerKindInfo& kind) {
  std::string text = fmt::format("[controller]\nkind = \"{}\"\n", kind.name);
  for (const ControllerKeyDoc& k : kind.keys)
    // The press cycle's decompression is a time or a rate, never both: the time is given.
    if (const auto v = OtherValue(k); v && k.key != "decompression_rate_n_per_s")
      text += fmt::format("{} = {}\n", k.key, *v);
  return text;
}

// The value the written file gives `key` in [controller], "" when it gives none.
std::string WrittenValue(const std::string& text, const std::string& key) {
  const std::size_t table = text.find("[controller]\n");
  const std::size_t at = text.find("\n" + key + " = ", table);
  if (at == std::string::npos || at > text.find("\n[", table + 1)) return "";
  const std::size_t from = at + key.size() + 4;
  return text.substr(from, text.find('\n', from) - from);
}

TEST(ControllerKeys, EveryKindsKeysReadAndWriteBackTheirValues) {
  const std::vector<ControllerKindInfo> kinds = ControllerKinds();
  ASSERT_EQ(kinds.size(), 12u);  // pd x2, open_loop, press_cycle, four laws x2
  for (const ControllerKindInfo& kind : kinds) {
    SCOPED_TRACE(kind.name);
    const std::string file = OtherTables(kind.name) + ControllerTable(kind);
    const Scenario s = ParseScenario(file, kind.name + ".toml");
    const std::string written = ScenarioToToml(s);
    EXPECT_EQ(WrittenValue(written, "kind"), "\"" + kind.name + "\"");
    EXPECT_EQ(ControllerKind(s.controller), kind.name);
    // metrics.json's gains are reusable as a [controller] table: each is one of the kind's keys.
    std::set<std::string> keys;
    for (const ControllerKeyDoc& k : kind.keys) keys.insert(k.key);
    for (const auto& [gain, value] : ControllerGains(s.controller).entries)
      EXPECT_TRUE(keys.contains(gain)) << gain << " is no key of " << kind.name;
    for (const ControllerKeyDoc& k : kind.keys) {
      if (k.key == "firmware_elf") continue;  // written only when set, with target = "atmega328p"
      const std::string value = WrittenValue(written, k.key);
      ASSERT_FALSE(value.empty()) << k.key << " is not written";
      if (const auto given = OtherValue(k); given && k.key != "decompression_rate_n_per_s") {
        EXPECT_DOUBLE_EQ(std::stod(value), std::stod(*given)) << k.key;
        EXPECT_NE(value, WrittenValue(ScenarioToToml(ParseScenario(OtherTables(kind.name) +
                                                                       "[controller]\nkind = \"" +
                                                                       kind.name + "\"\n",
                                                                   "defaults.toml")),
                                      k.key))
            << k.key << ": the test's value is its default";
      }
    }
    EXPECT_EQ(ScenarioToToml(ParseScenario(written, "written.toml")), written);
  }
}

TEST(ControllerKeys, AKeyOutsideTheKindsTableIsRefusedNamingItsKeys) {
  for (const ControllerKindInfo& kind : ControllerKinds()) {
    SCOPED_TRACE(kind.name);
    std::set<std::string> allowed{"kind"};
    for (const ControllerKeyDoc& k : kind.keys)
      if (k.key != "firmware_elf") allowed.insert(k.key);  // read only when given
    std::string list;
    for (const std::string& k : allowed) list += (list.empty() ? "" : ", ") + k;
    const std::string file =
        OtherTables(kind.name) +
        fmt::format("[controller]\nkind = \"{}\"\nbogus_gain_v = 1.0\n", kind.name);
    try {
      ParseScenario(file, "unknown.toml");
      ADD_FAILURE() << "accepted an unknown key";
    } catch (const UnknownKeyError& e) {
      EXPECT_THAT(e.what(),
                  ::testing::EndsWith(fmt::format(
                      "unknown key \"bogus_gain_v\" in [controller]; allowed here: {}", list)));
    }
  }
}

// The reader finds each kind by its descriptor's name and starts from the descriptor's defaults: a
// table naming the kind alone reads back as those defaults, gain for gain (a law's designed for
// the paper's plant, the default one).
TEST(ControllerKeys, AKindsNameGivesItsDescriptorsDefaultsAsTheReaderReadsThem) {
  std::set<std::string> names;
  for (const ControllerKindInfo& kind : ControllerKinds()) {
    SCOPED_TRACE(kind.name);
    EXPECT_TRUE(names.insert(kind.name).second) << "two kinds named " << kind.name;
    const std::optional<ControllerOptions> named = ControllerNamed(kind.name);
    ASSERT_TRUE(named.has_value());
    EXPECT_EQ(ControllerKind(*named), kind.name);
    const Scenario read = ParseScenario(
        OtherTables(kind.name) + "[controller]\nkind = \"" + kind.name + "\"\n", "named.toml");
    const NamedValues want = ControllerGains(read.controller);
    const NamedValues got = ControllerGains(*named);
    ASSERT_EQ(got.entries.size(), want.entries.size());
    for (std::size_t i = 0; i < want.entries.size(); ++i) {
      EXPECT_EQ(got.entries[i].first, want.entries[i].first);
      EXPECT_DOUBLE_EQ(got.entries[i].second, want.entries[i].second) << want.entries[i].first;
    }
  }
  EXPECT_EQ(names.size(), 12u);
  EXPECT_FALSE(ControllerNamed("pd").has_value());
  EXPECT_FALSE(ControllerNamed("pid_microcontrollers").has_value());
}

// tune's hooks against the gains the kind reports by key: the gains SetPositionGains sets are the
// ones ControllerGains lists and PositionGainsOf reads back; a PD keeps no Ki.
TEST(ControllerKeys, PositionGainsSetAreTheKindsReportedGains) {
  int with_loop = 0;
  for (const ControllerKindInfo& kind : ControllerKinds()) {
    SCOPED_TRACE(kind.name);
    ControllerOptions c = *ControllerNamed(kind.name);
    if (!PositionGainsOf(c)) {
      EXPECT_FALSE(kind.name.starts_with("p")) << "pd, pid and press_cycle have a position loop";
      continue;
    }
    ++with_loop;
    SetPositionGains(c, 123.0, 4.5, 6.75);
    const NamedValues g = ControllerGains(c);
    EXPECT_EQ(g.Find("kp_v_per_m"), 123.0);
    EXPECT_EQ(g.Find("kd_v_s_per_m"), 6.75);
    const PositionGains read = *PositionGainsOf(c);
    EXPECT_EQ(read.kp_v_per_m, 123.0);
    EXPECT_EQ(read.kd_v_s_per_m, 6.75);
    EXPECT_EQ(read.ki_v_per_m_s, g.Find("ki_v_per_m_s").value_or(0.0));
    EXPECT_EQ(read.integral, g.Find("ki_v_per_m_s").has_value());
  }
  EXPECT_EQ(with_loop, 5);  // pd x2, pid x2, press_cycle
}

}  // namespace
}  // namespace hydroservo
