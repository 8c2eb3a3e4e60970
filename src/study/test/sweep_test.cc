#include "study/sweep.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "io/scenario_file.h"
#include "io/scenario_override.h"
#include "io/toml_reader.h"
#include "simulation/metrics.h"

namespace hydroservo {
namespace {

std::vector<SweepRow> Rows(const toml::table& base, const SweepOptions& o) {
  std::vector<SweepRow> rows;
  RunSweep(base, "s.toml", SweepPlan(base, "s.toml", o), o,
           [&](SweepRow& row) { rows.push_back(row); });
  return rows;
}

std::string Table(const std::vector<SweepRow>& rows, const std::vector<std::string>& keys) {
  std::string csv = SweepHeader(keys);
  for (const SweepRow& r : rows) csv += SweepRowCsv(r);
  return csv;
}

TEST(Sweep, GridRunsEveryCombinationInOrder) {
  const toml::table base = ParseToml("", "s.toml");
  SweepOptions o;
  o.grid = {{"plant.mass_kg", {5.0, 9.19}}, {"controller.kp_v_per_m", {500.0, 1000.0, 2000.0}}};
  const std::vector<SweepRow> rows = Rows(base, o);
  ASSERT_EQ(rows.size(), 6u);
  for (std::size_t i = 0; i < rows.size(); ++i) EXPECT_EQ(rows[i].index, static_cast<long>(i));
  EXPECT_EQ(rows[4].values, (std::vector<double>{9.19, 1000.0}));
  // A higher gain rises faster: the runs really differ.
  EXPECT_GT(*rows[3].metrics->rise_time_s, *rows[5].metrics->rise_time_s);
}

// Issue 25.11: each draw's reader redesigned the PID's feedforward for the draw's own plant, so
// a robustness study measured a controller that knew the perturbation. The design is frozen on
// the nominal scenario; --redesign keeps the old behaviour, on request.
TEST(Sweep, TheDesignIsTheNominalsAndEachRunPerturbsThePlantOnly) {
  // A ramp, which the feedforward acts on (a step has no velocity to feed forward).
  const toml::table base = ParseToml(
      "[controller]\nkind = \"pid_microcontroller\"\n[reference]\nkind = \"ramp\"\n"
      "rate_m_per_s = 0.05\nfinal_m = 0.04\n",
      "s.toml");
  const auto feedforward = [](const Scenario& s) {
    return std::get<MicrocontrollerLawOptions>(s.controller).law.velocity_feedforward_v_s_per_m;
  };
  const std::vector<std::pair<std::string, double>> weaker{{"plant.supply_pressure_pa", 2.5e6}};
  const double nominal = feedforward(OverrideScenario(base, "s.toml", {}));
  const double redesigned = feedforward(OverrideScenario(base, "s.toml", weaker));
  const double frozen =
      feedforward(OverrideScenario(FreezeDesign(base, "s.toml"), "s.toml", weaker));
  EXPECT_NE(redesigned, nominal);  // the feedforward follows the valve's gain, sqrt(P_s)
  EXPECT_EQ(frozen, nominal);
  // The frozen run is the nominal controller on the weaker plant: the same result as a file
  // that spells the nominal's gains.
  SweepOptions o;
  o.grid = {{"plant.supply_pressure_pa", {2.5e6}}};
  const double frozen_rms = *Rows(base, o).at(0).metrics->rms_tracking_error_m;
  o.redesign = true;
  const double redesigned_rms = *Rows(base, o).at(0).metrics->rms_tracking_error_m;
  Scenario by_hand = OverrideScenario(base, "s.toml", weaker);
  std::get<MicrocontrollerLawOptions>(by_hand.controller).law.velocity_feedforward_v_s_per_m =
      nominal;
  EXPECT_EQ(
      frozen_rms,
      *ComputeMetrics(Simulate(by_hand).signals, by_hand.reference, true).rms_tracking_error_m);
  EXPECT_NE(frozen_rms, redesigned_rms);
}

TEST(Sweep, EveryKeyAndValueIsCheckedBeforeTheFirstRun) {
  const toml::table base = ParseToml("", "s.toml");
  SweepOptions o;
  o.grid = {{"plant.mass_kg", {9.19, -1.0}}, {"controller.kp_v_per_m", {500.0}}};
  int runs = 0;
  const auto count = [&](SweepRow&) { ++runs; };
  EXPECT_THAT([&] { RunSweep(base, "s.toml", SweepPlan(base, "s.toml", o), o, count); },
              ::testing::ThrowsMessage<ScenarioError>(::testing::HasSubstr(
                  "--vary plant.mass_kg=-1: s.toml: [plant] mass_kg: parameter mass_kg = -1 kg "
                  "violates the rule > 0")));
  o.grid = {{"plant.mas_kg", {5.0}}};
  EXPECT_THAT([&] { RunSweep(base, "s.toml", SweepPlan(base, "s.toml", o), o, count); },
              ::testing::ThrowsMessage<ScenarioError>(
                  ::testing::HasSubstr("unknown key \"mas_kg\" in [plant]")));
  o.grid = {{"controller.delay_samples", {1.5}}};
  EXPECT_THAT([&] { RunSweep(base, "s.toml", SweepPlan(base, "s.toml", o), o, count); },
              ::testing::ThrowsMessage<ScenarioError>(::testing::HasSubstr("whole number")));
  EXPECT_EQ(runs, 0);
}

TEST(Sweep, ARunThatFailsKeepsItsReason) {
  // The nominal mass passes the check; a spread of 100 % draws negative masses, which only the
  // run itself refuses.
  const toml::table base = ParseToml("[simulation]\nduration_s = 0.05\n", "s.toml");
  SweepOptions o;
  o.monte_carlo = 40;
  o.spreads = {{"plant.mass_kg", 1.0}};
  const SweepSummary summary =
      RunSweep(base, "s.toml", SweepPlan(base, "s.toml", o), o, [](SweepRow& row) {
        if (row.metrics) return;
        EXPECT_LE(row.values[0], 0.0);
        EXPECT_THAT(row.error, ::testing::HasSubstr("violates the rule > 0"));
      });
  EXPECT_EQ(summary.runs, 40);
  EXPECT_GT(summary.failed, 0);  // P(N(0,1) < -1) = 16 %: about 6 of 40
}

TEST(Sweep, ARunThatStopsNamesTheSolverThatRan) {
  const toml::table base = ParseToml("", "s.toml");
  SweepOptions o;
  o.grid = {{"solver.max_steps", {50.0, 100000.0}}};
  const std::vector<SweepRow> rows = Rows(base, o);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_THAT(rows[0].error, ::testing::HasSubstr("more than max_steps = 50 steps"));
  EXPECT_EQ(rows[0].solver, "dopri5");
  EXPECT_EQ(rows[0].steps, 51);  // the step past the limit stopped it
  EXPECT_TRUE(rows[1].error.empty());
  EXPECT_EQ(rows[1].solver, "dopri5");
  // CVODE stops inside its own call: the counts are its, up to there.
  const toml::table bdf = ParseToml("[solver]\nmethod = \"bdf\"\n", "s.toml");
  o.grid = {{"solver.max_steps", {5.0}}};
  const std::vector<SweepRow> stopped = Rows(bdf, o);
  ASSERT_EQ(stopped.size(), 1u);
  EXPECT_EQ(stopped[0].solver, "bdf");
  EXPECT_GE(stopped[0].steps, 5);
}

TEST(Sweep, EachRowRecordsWhyItsRunEnded) {
  const toml::table base = ParseToml("[simulation]\nduration_s = 0.05\n", "s.toml");
  SweepOptions o;
  o.grid = {{"solver.max_steps", {20.0, 100000.0}}};
  o.keep_signals_of_first = 2;
  const std::vector<SweepRow> rows = Rows(base, o);
  ASSERT_EQ(rows.size(), 2u);
  ASSERT_TRUE(rows[0].status && rows[1].status);
  // The stopped run keeps its log up to the stop; the whole run's reaches the duration.
  ASSERT_FALSE(rows[0].signals.empty());
  EXPECT_LT(rows[0].signals.Column("t_s").back(), 0.05 - 1e-9);
  EXPECT_NEAR(rows[1].signals.Column("t_s").back(), 0.05, 1e-12);
  EXPECT_EQ(*rows[0].status, TerminationStatus::kTooMuchWork);
  EXPECT_EQ(*rows[1].status, TerminationStatus::kCompleted);
  // sweep.csv's stop column, just before the error: the status of a run that stopped only.
  EXPECT_EQ(StopName(rows[0]), "too_much_work");
  EXPECT_EQ(StopName(rows[1]), "");
  EXPECT_THAT(SweepRowCsv(rows[0]), ::testing::HasSubstr(",too_much_work,\"simulation stopped"));
  EXPECT_THAT(SweepHeader({"solver.max_steps"}),
              ::testing::EndsWith(",press_verdict,stop,error\n"));
  // A run the scenario reader refuses never started: no status, its error says why.
  SweepOptions mc;
  mc.monte_carlo = 40;
  mc.spreads = {{"plant.mass_kg", 1.0}};
  for (const SweepRow& row : Rows(base, mc)) {
    if (row.values[0] > 0.0) continue;
    EXPECT_FALSE(row.status);
    EXPECT_EQ(StopName(row), "");
    EXPECT_FALSE(row.error.empty());
  }
}

TEST(Sweep, SameTableWhateverTheJobsAndTheShards) {
  const toml::table base = ParseToml("[simulation]\nduration_s = 0.3\n", "s.toml");
  SweepOptions o;
  o.monte_carlo = 7;
  o.seed = 42;
  o.spreads = {{"plant.bulk_modulus_pa", 0.2}, {"plant.mass_kg", 0.1}};
  const std::vector<std::string> keys{"plant.bulk_modulus_pa", "plant.mass_kg"};
  o.jobs = 1;
  const std::string one = Table(Rows(base, o), keys);
  o.jobs = 3;
  EXPECT_EQ(Table(Rows(base, o), keys), one);
  std::vector<std::string> shards;
  for (int k = 1; k <= 3; ++k) {
    o.shard_index = k;
    o.shard_count = 3;
    shards.push_back(Table(Rows(base, o), keys));
  }
  EXPECT_EQ(MergeSweepTables(shards, 7), one);
  EXPECT_THROW(MergeSweepTables({shards[0], shards[1]}, 7), std::invalid_argument);
  EXPECT_THROW(MergeSweepTables({shards[0], shards[0]}, 7), std::invalid_argument);
  // Another seed draws other values.
  o = {};
  o.monte_carlo = 7;
  o.seed = 43;
  o.spreads = {{"plant.bulk_modulus_pa", 0.2}, {"plant.mass_kg", 0.1}};
  EXPECT_NE(Table(Rows(base, o), keys), one);
}

TEST(Sweep, MonteCarloDrawsHaveTheStatedSpread) {
  const toml::table base = ParseToml("", "s.toml");
  SweepOptions o;
  o.monte_carlo = 4000;
  o.spreads = {{"plant.mass_kg", 0.1}};
  const SweepPlan plan(base, "s.toml", o);
  ASSERT_EQ(plan.size(), 4000);
  double sum = 0, sum_sq = 0;
  for (long i = 0; i < plan.size(); ++i) {
    const double v = plan.Run(i).values[0].second;
    sum += v;
    sum_sq += v * v;
  }
  const double mean = sum / 4000, sd = std::sqrt(sum_sq / 4000 - mean * mean);
  EXPECT_NEAR(mean, 9.19, 3 * 0.919 / std::sqrt(4000.0));
  EXPECT_NEAR(sd / 0.919, 1.0, 0.05);
}

// The worst-case corners: every combination of each key at nominal (1 - r) and (1 + r), the
// first key's sign varying slowest, as a two-level full factorial design lists them.
TEST(Sweep, CornersRunEachKeyAtItsTwoLimits) {
  const toml::table base = ParseToml("[plant]\nmass_kg = 20.0\n", "s.toml");
  SweepOptions o;
  o.corners = true;
  o.spreads = {{"plant.mass_kg", 0.1}, {"plant.bulk_modulus_pa", 0.25}};
  const SweepPlan plan(base, "s.toml", o);
  ASSERT_EQ(plan.size(), 4);
  const double beta_pa = NominalValue(base, "s.toml", "plant.bulk_modulus_pa");
  const double mass[] = {18.0, 18.0, 22.0, 22.0};
  const double beta[] = {0.75 * beta_pa, 1.25 * beta_pa, 0.75 * beta_pa, 1.25 * beta_pa};
  for (long i = 0; i < 4; ++i) {
    const SweepRun run = plan.Run(i);
    EXPECT_DOUBLE_EQ(run.values[0].second, mass[i]) << i;
    EXPECT_DOUBLE_EQ(run.values[1].second, beta[i]) << i;
  }
  // Corners are a design of their own: no shape, a low corner of the value's sign, not with
  // draws, and not more than 2^20 runs.
  o.spreads[1].shape = SpreadShape::kLognormal;
  EXPECT_THROW(SweepPlan(base, "s.toml", o), std::invalid_argument);
  o.spreads[1] = {"plant.bulk_modulus_pa", 1.0};
  EXPECT_THROW(SweepPlan(base, "s.toml", o), std::invalid_argument);
  o.spreads[1].relative = 0.25;
  o.monte_carlo = 3;
  EXPECT_THROW(SweepPlan(base, "s.toml", o), std::invalid_argument);
  o.monte_carlo = 0;
  o.spreads.assign(kMostCornerKeys + 1, {"plant.mass_kg", 0.1});
  EXPECT_THROW(SweepPlan(base, "s.toml", o), std::invalid_argument);
}

// Each key's shape draws as its definition says, inside a study.
TEST(Sweep, ALognormalSpreadNeverDrawsANegativeValue) {
  const toml::table base = ParseToml("", "s.toml");
  SweepOptions o;
  o.monte_carlo = 20000;
  o.spreads = {{"plant.mass_kg", 0.5}, {"plant.bulk_modulus_pa", 0.5, SpreadShape::kLognormal}};
  const SweepPlan plan(base, "s.toml", o);
  int negative_masses = 0;
  for (long i = 0; i < plan.size(); ++i) {
    const SweepRun run = plan.Run(i);
    negative_masses += run.values[0].second < 0.0;
    ASSERT_GT(run.values[1].second, 0.0) << i;
  }
  EXPECT_GT(negative_masses, 100);  // a normal 50 % spread goes below 0 in 2.3 % of draws
}

TEST(Sweep, AStudyThatCannotMeanWhatItSaysIsRefused) {
  const auto message = [](const std::string& text, const SweepOptions& o) {
    const toml::table base = ParseToml(text, "s.toml");
    try {
      SweepPlan(base, "s.toml", o);
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  SweepOptions o;
  // Every draw of a whole-number key would fail: refused before the first.
  o.monte_carlo = 10;
  o.spreads = {{"sensor.adc_bits", 0.1}};
  EXPECT_THAT(message("[sensor]\nadc_bits = 12\n", o),
              ::testing::HasSubstr("--spread sensor.adc_bits=0.1: sensor.adc_bits takes whole "
                                   "numbers"));
  // A key the file leaves out is drawn around its default (Kp 1000 V/m); one the scenario does not
  // read has none.
  o.spreads = {{"controller.kp_v_per_m", 0.1}};
  EXPECT_EQ(message("", o), "accepted");
  o.spreads = {{"plant.mas_kg", 0.1}};
  EXPECT_THAT(message("", o), ::testing::HasSubstr("unknown key \"mas_kg\" in [plant]"));
  o.spreads = {{"sensor.noise_std_v", 0.1}};
  EXPECT_THAT(message("[controller]\nkind = \"pd_continuous\"\n", o),
              ::testing::HasSubstr("sensor.noise_std_v has no value to spread around"));
  // A real-valued key the file writes without a decimal point is drawn.
  o.spreads = {{"plant.mass_kg", 0.1}};
  EXPECT_EQ(message("[plant]\nmass_kg = 5\n", o), "accepted");
  // A real-valued key whose trial value (0.61 + 0.5) breaks another rule (<= 1) is still drawn.
  o.spreads = {{"plant.discharge_coefficient", 0.01}};
  EXPECT_EQ(message("", o), "accepted");
  o.monte_carlo = 0;
  EXPECT_THAT(message("", o), ::testing::HasSubstr("--spread needs --monte-carlo N with N >= 1"));
  // A grid value given twice runs one scenario twice.
  o.spreads.clear();
  o.grid = {{"plant.mass_kg", {5.0, 5.0, 5.0}}};
  EXPECT_THAT(message("", o),
              ::testing::HasSubstr("--vary plant.mass_kg: the value 5 is given more than once"));
  o.grid = {{"plant.mass_kg", {10.0, 12.0, 10.0}}};
  EXPECT_THAT(message("", o), ::testing::HasSubstr("the value 10 is given more than once"));
}

}  // namespace
}  // namespace hydroservo
