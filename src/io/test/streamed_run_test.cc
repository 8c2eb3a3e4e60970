// A run streamed to disk (SimulateStreamed) against the same run held whole (Simulate): the same
// signals.csv and metrics.json bytes and warnings, on every example and on random presses, with
// only the metrics' columns kept in memory; a run that fails leaves no file.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "io/run_metrics_json.h"
#include "io/scenario_file.h"
#include "io/signals_csv.h"
#include "io/streamed_run.h"
#include "io/test/scratch_folder.h"
#include "simulation/end_stop_contacts.h"
#include "simulation/kept_signals.h"
#include "simulation/metrics.h"
#include "simulation/result_warnings.h"
#include "study/test/random_press.h"

namespace hydroservo {
namespace {

struct Written {
  std::string csv, metrics;
  std::vector<std::string> warnings;
  std::size_t rows;
};

Written Describe(const Scenario& s, const SimulationResult& r, std::string csv) {
  const RunMetrics m = ComputeMetrics(r.signals, s.reference, s.tracks_reference());
  return {std::move(csv), RunMetricsJson(s, r, m).dump(2), ResultWarnings(s, r), r.signals.size()};
}

class StreamedRunTest : public ScratchFolderTest {
 protected:
  void ExpectSameBytes(const Scenario& s, const std::string& what) {
    const SimulationResult whole = Simulate(s);
    const Written expected = Describe(s, whole, SignalsToCsv(whole.signals));
    const std::filesystem::path path = dir_ / "signals.csv";
    SimulationResult streamed;
    {
      AtomicFile file(path);
      streamed = SimulateStreamed(s, file);
      file.Commit();
    }
    const Written got = Describe(s, streamed, ReadBytes(path));
    SCOPED_TRACE(what);
    EXPECT_GT(expected.rows, 100u);
    EXPECT_EQ(got.rows, expected.rows);
    EXPECT_EQ(got.csv.size(), expected.csv.size());
    EXPECT_TRUE(got.csv == expected.csv) << "signals.csv differs";
    EXPECT_EQ(got.metrics, expected.metrics);
    EXPECT_EQ(got.warnings, expected.warnings);
    // Only the metrics' columns stayed in memory, each the whole log's.
    EXPECT_LT(streamed.signals.names().size(), whole.signals.names().size());
    for (const std::string& name : streamed.signals.names()) {
      const auto a = streamed.signals.Column(name), b = whole.signals.Column(name);
      ASSERT_EQ(a.size(), b.size()) << name;
      EXPECT_TRUE(std::equal(a.begin(), a.end(), b.begin(), b.end(), [](double x, double y) {
        return x == y || (std::isnan(x) && std::isnan(y));
      })) << name;
    }
  }
};

TEST_F(StreamedRunTest, GivesTheInMemoryRunsBytesOnEveryExample) {
  int examples = 0;
  for (const auto& entry : std::filesystem::directory_iterator(HYDROSERVO_EXAMPLES_DIR)) {
    if (entry.path().extension() != ".toml") continue;
    ExpectSameBytes(LoadScenario(entry.path().string()), entry.path().filename().string());
    ++examples;
  }
  EXPECT_GE(examples, 5);
}

TEST_F(StreamedRunTest, GivesTheInMemoryRunsBytesOnRandomPresses) {
  for (std::uint64_t seed : {3u, 11u, 29u}) {
    const random_press::PressDraw draw = random_press::RandomPress(seed);
    ExpectSameBytes(draw.scenario, draw.summary);
  }
}

TEST(KeptSignals, KeepsTheMetricsColumnsOfThePapersPlant) {
  const Scenario s = DefaultScenario();
  KeptSignals kept;
  SimulateOptions options;
  options.signal_sink = &kept;
  const SimulationResult r = Simulate(s, options);
  EXPECT_TRUE(r.signals.empty());  // the rows went to the sink
  const std::vector<std::string> expected{"t_s", "reference_m", "position_m", "velocity_m_s",
                                          "load_pressure_pa"};
  EXPECT_EQ(kept.log().names(), expected);
  EXPECT_EQ(kept.log().size(), Simulate(s).signals.size());
  // The default run's figures, from the kept columns alone.
  const RunMetrics m = ComputeMetrics(kept.log(), s.reference, s.tracks_reference());
  EXPECT_NEAR(*m.rise_time_s, 0.3056, 5e-5);
  EXPECT_NEAR(*m.settling_time_s, 0.4858, 5e-5);
  EXPECT_NEAR(m.final_position_m, 38.9238e-3, 5e-8);
}

TEST(KeptSignals, KeepsTheColumnsAskedBesidesInTheRunsOrder) {
  KeptSignals kept({"command_v", "no_such_signal"});
  SimulateOptions options;
  options.signal_sink = &kept;
  Simulate(DefaultScenario(), options);
  const std::vector<std::string> expected{"t_s",          "reference_m",      "position_m",
                                          "velocity_m_s", "load_pressure_pa", "command_v"};
  EXPECT_EQ(kept.log().names(), expected);
}

TEST_F(StreamedRunTest, ARunThatFailsLeavesNoFile) {
  const Scenario s = DefaultScenario();
  int polls = 0;
  SimulateOptions options;
  options.poll = [&] {
    if (++polls == 500) throw std::runtime_error("stopped by the test");
  };
  {
    AtomicFile file(dir_ / "signals.csv");
    EXPECT_THROW(SimulateStreamed(s, file, options), std::runtime_error);
    // The temporary the rows went to, removed with the file unless committed.
    EXPECT_TRUE(std::filesystem::exists(file.temporary()));
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir_));
}

}  // namespace
}  // namespace hydroservo
