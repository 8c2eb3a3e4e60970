#include "study/sweep.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "io/toml_reader.h"

namespace hydroservo {
namespace {

std::string Table(const std::vector<SweepRow>& rows, const std::vector<std::string>& keys) {
  std::string csv = SweepHeader(keys);
  for (const SweepRow& r : rows) csv += SweepRowCsv(r);
  return csv;
}

TEST(Sweep, GridRunsEveryCombinationInOrderAndReportsFailures) {
  const toml::table base = ParseToml("", "s.toml");
  SweepOptions o;
  o.grid = {{"plant.mass_kg", {-1.0, 9.19}}, {"controller.kp_v_per_m", {500.0, 1000.0, 2000.0}}};
  const std::vector<SweepRow> rows = RunSweep(base, "s.toml", o);
  ASSERT_EQ(rows.size(), 6u);
  EXPECT_EQ(rows[4].values, (std::vector<double>{9.19, 1000.0}));
  for (int i = 0; i < 3; ++i) {
    EXPECT_FALSE(rows[static_cast<std::size_t>(i)].metrics.has_value());
    EXPECT_THAT(rows[static_cast<std::size_t>(i)].error,
                ::testing::HasSubstr("mass_kg = -1 kg violates the rule > 0"));
  }
  // A higher gain rises faster: the runs really differ.
  EXPECT_GT(*rows[3].metrics->rise_time_s, *rows[5].metrics->rise_time_s);
}

TEST(Sweep, SameTableWhateverTheJobsAndTheShards) {
  const toml::table base = ParseToml("[simulation]\nduration_s = 0.3\n", "s.toml");
  SweepOptions o;
  o.monte_carlo = 7;
  o.seed = 42;
  o.spreads = {{"plant.bulk_modulus_pa", 0.2}, {"plant.mass_kg", 0.1}};
  const std::vector<std::string> keys{"plant.bulk_modulus_pa", "plant.mass_kg"};
  o.jobs = 1;
  const std::string one = Table(RunSweep(base, "s.toml", o), keys);
  o.jobs = 3;
  EXPECT_EQ(Table(RunSweep(base, "s.toml", o), keys), one);
  std::vector<std::string> shards;
  for (int k = 1; k <= 3; ++k) {
    o.shard_index = k;
    o.shard_count = 3;
    shards.push_back(Table(RunSweep(base, "s.toml", o), keys));
  }
  EXPECT_EQ(MergeSweepTables(shards), one);
  EXPECT_THROW(MergeSweepTables({shards[0], shards[0]}), std::invalid_argument);
  // Another seed draws other values.
  o = {};
  o.monte_carlo = 7;
  o.seed = 43;
  o.spreads = {{"plant.bulk_modulus_pa", 0.2}, {"plant.mass_kg", 0.1}};
  EXPECT_NE(Table(RunSweep(base, "s.toml", o), keys), one);
}

TEST(Sweep, MonteCarloDrawsHaveTheStatedSpread) {
  const toml::table base = ParseToml("", "s.toml");
  SweepOptions o;
  o.monte_carlo = 4000;
  o.spreads = {{"plant.mass_kg", 0.1}};
  const std::vector<SweepRun> runs = PlanSweep(base, "s.toml", o);
  double sum = 0, sum_sq = 0;
  for (const SweepRun& r : runs) {
    sum += r.values[0].second;
    sum_sq += r.values[0].second * r.values[0].second;
  }
  const double mean = sum / 4000, sd = std::sqrt(sum_sq / 4000 - mean * mean);
  EXPECT_NEAR(mean, 9.19, 3 * 0.919 / std::sqrt(4000.0));
  EXPECT_NEAR(sd / 0.919, 1.0, 0.05);
}

}  // namespace
}  // namespace hydroservo
