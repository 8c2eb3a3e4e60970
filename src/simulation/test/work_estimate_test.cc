// The work estimate against what runs take, and the refusals of runs that would never end or
// would fill the disk (each of which started today without a word).

#include "simulation/work_estimate.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "simulation/components.h"
#include "simulation/simulator.h"
#include "simulation/test/validation_error_of.h"

namespace hydroservo {
namespace {

using ::testing::HasSubstr;

double& PeriodOf(Scenario& s) {
  return std::get<MicrocontrollerPdOptions>(s.controller).sample_period_s;
}

TEST(WorkEstimate, CountsWhatTheDefaultRunTakes) {
  const Scenario s = DefaultScenario();
  const SimulationResult r = Simulate(s);
  const WorkEstimate w = EstimateWork(s, r.signals.names().size());
  EXPECT_EQ(w.controller_samples, static_cast<double>(r.counters.controller_samples));  // 1000
  EXPECT_EQ(w.output_rows, static_cast<double>(r.signals.size()));                      // 1001
  EXPECT_EQ(SignalColumnCount(*MakePlant(s)), r.signals.names().size());
  EXPECT_EQ(w.steps_lower_bound, 0.0);  // dopri5: no bound known before the run
  EXPECT_EQ(w.output_bytes, 1001.0 * 9 * kEstimatedCsvBytesPerField);
}

TEST(WorkEstimate, Rk4TakesAtLeastDurationOverItsStep) {
  Scenario s = DefaultScenario();
  s.solver.method = SolverMethod::kRk4;
  s.solver.fixed_step_s = 2.5e-6;  // 400,000 steps in the second, more than the 1000 samples
  s.duration_s = 0.1;
  const WorkEstimate w = EstimateWork(s, 9);
  EXPECT_EQ(w.steps_lower_bound, 40'000.0);
  const SimulationResult r = Simulate(s);
  EXPECT_GE(static_cast<double>(r.counters.steps), w.steps_lower_bound);
  EXPECT_LT(static_cast<double>(r.counters.steps), 1.1 * w.steps_lower_bound);
}

TEST(WorkEstimate, ASamplePeriodOfAPicosecondIsRefusedWithTheCountAndTheKey) {
  Scenario s = DefaultScenario();
  PeriodOf(s) = 1e-12;  // 1e12 samples: about 14 hours
  EXPECT_THAT(ValidationErrorOf(s),
              HasSubstr("the run would take 1e+12 controller samples (duration_s = "
                        "1 s at controller sample_period_s = 1e-12 s)"));
  EXPECT_THAT(ValidationErrorOf(s), HasSubstr("more than [simulation] max_samples = 1e+09"));
  // The smallest double: an infinite count, refused as well.
  PeriodOf(s) = std::numeric_limits<double>::denorm_min();
  EXPECT_THAT(ValidationErrorOf(s), HasSubstr("the run would take inf controller samples"));
  // The cap counts the samples: 1000 in the default second.
  PeriodOf(s) = 1e-3;
  s.max_samples = 999;
  EXPECT_THAT(ValidationErrorOf(s), HasSubstr("1e+03 controller samples"));
  s.max_samples = 1000;
  EXPECT_EQ(ValidationErrorOf(s), "no error");
  s.max_samples = 0.0;
  EXPECT_THAT(ValidationErrorOf(s), HasSubstr("max_samples = 0 must be > 0"));
}

TEST(WorkEstimate, Rk4AtAPicosecondStepIsRefused) {
  Scenario s = DefaultScenario();
  s.solver.method = SolverMethod::kRk4;
  s.solver.fixed_step_s = 1e-12;
  EXPECT_THAT(ValidationErrorOf(s),
              HasSubstr("rk4 would take at least 1e+12 steps (duration_s = 1 s at "
                        "[solver] fixed_step_s = 1e-12 s)"));
}

TEST(WorkEstimate, ARunThatWouldWriteGigabytesIsRefusedUnlessTheCapIsRaised) {
  Scenario s = DefaultScenario();
  s.duration_s = 1e4;  // 1e7 rows of 9 signals: 1.8 GB of CSV, more in memory
  EXPECT_THAT(ValidationErrorOf(s),
              HasSubstr("the run would write 1e+07 rows of 9 signals (duration_s = "
                        "10000 s at output_step_s = 0.001 s), about 1.8 GB of "
                        "signals.csv, more than [simulation] max_output_bytes = "
                        "1e+09 (1 GB)"));
  s.max_output_bytes = 2e9;
  EXPECT_EQ(ValidationErrorOf(s), "no error");
  s.max_output_bytes = 0.0;
  EXPECT_THAT(ValidationErrorOf(s), HasSubstr("max_output_bytes = 0 must be > 0"));
}

}  // namespace
}  // namespace hydroservo
