// The property suite's tune check: on a sample of the random presses (random_loop.h) with a PD or
// PID loop, what tune claims holds on its own tuned loop. A failure prints the seed and the
// scenario as TOML, as random_press_test.cc does:
//   hydroservo tune replay.toml --max-evaluations 30

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "report/tuning_text.h"
#include "simulation/metrics.h"
#include "simulation/simulation_error.h"
#include "simulation/simulator.h"
#include "study/test/press_suite.h"
#include "study/test/random_loop.h"
#include "study/tuning.h"

namespace hydroservo {
namespace {

using random_press::KindOf;
using random_press::Replay;

// Every kTuneEvery-th seed, when its loop drawn again is a PD or PID: 30 evaluations cost about
// 0.2 s a press.
constexpr int kTuneEvery = 10;
constexpr int kEvaluations = 30;

bool IsPdOrPid(const std::string& kind) {
  return kind.rfind("pd_", 0) == 0 || kind.rfind("pid_", 0) == 0;
}

// What a feasible result claims: every model's margins at or above the floors (to COBYLA's
// constraint tolerance) on a stable closed loop, a tuned step that does not oscillate, and a
// simulation check that says so. Returns the smallest margin over the floor (dB or deg).
double ExpectFeasibleClaimsHold(const TuningResult& r, const TuningOptions& o,
                                const std::string& replay) {
  double slack = std::numeric_limits<double>::infinity();
  for (const ModelMargins& m : r.models) {
    EXPECT_TRUE(m.closed_loop_stable) << m.label << "\n" << replay;
    EXPECT_GE(m.gain_margin_db, o.min_gain_margin_db - kMarginToleranceDbOrDeg) << m.label << "\n"
                                                                                << replay;
    EXPECT_GE(m.phase_margin_deg, o.min_phase_margin_deg - kMarginToleranceDbOrDeg)
        << m.label << "\n"
        << replay;
    slack = std::min({slack, m.gain_margin_db - o.min_gain_margin_db,
                      m.phase_margin_deg - o.min_phase_margin_deg});
  }
  EXPECT_FALSE(r.models.empty()) << replay;
  try {
    const SimulationResult run = Simulate(r.tuned);
    const RunMetrics metrics =
        ComputeMetrics(run.signals, r.tuned.reference, r.tuned.tracks_reference());
    EXPECT_NE(StepVerdict(metrics, r.tuned.reference.is_step()), "oscillating")
        << "tune said feasible: " << SimulationCheckSummary(r.simulation_check) << "\n"
        << replay;
  } catch (const SimulationError& e) {
    ADD_FAILURE() << "tune said feasible, its tuned loop stops: " << e.what() << "\n" << replay;
  }
  EXPECT_TRUE(r.simulation_check.ran) << replay;
  EXPECT_TRUE(r.simulation_check.passed()) << SimulationCheckSummary(r.simulation_check) << "\n"
                                           << replay;
  return slack;
}

TEST(RandomPressTune, TunesClaimsHoldOnItsTunedLoop) {
  const int n = random_press::PressCount();
  TuningOptions o;
  o.max_evaluations = kEvaluations;
  int tuned = 0, feasible = 0, refused = 0;
  double least_slack = std::numeric_limits<double>::infinity();
  std::string first_refusal;
  for (int k = 0; k < n && !HasFailure(); k += kTuneEvery) {
    const random_press::PressDraw d = random_press::RandomLoop(random_press::SeedOf(k));
    if (!IsPdOrPid(KindOf(d.scenario))) continue;
    const std::string replay = Replay(d);
    TuningResult r;
    try {
      r = Tune(d.scenario, o);
    } catch (const std::invalid_argument& e) {
      // A start that cannot run is refused, named: "tune: the starting design's run fails: ...".
      ++refused;
      EXPECT_NE(std::string(e.what()).find("tune: "), std::string::npos) << e.what() << replay;
      if (first_refusal.empty()) first_refusal = "seed " + std::to_string(d.seed) + ": " + e.what();
      continue;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not a clear refusal: " << e.what() << "\n" << replay;
      continue;
    }
    ++tuned;
    if (r.feasible) {
      ++feasible;
      least_slack = std::min(least_slack, ExpectFeasibleClaimsHold(r, o, replay));
    } else {
      EXPECT_FALSE(TuningInfeasibility(r).empty()) << replay;
      EXPECT_EQ(SearchSummary(r).find("converged"), std::string::npos) << SearchSummary(r) << "\n"
                                                                       << replay;
    }
  }
  std::printf(
      "tune on random presses: %d tuned (%d feasible), %d refused; least margin over its floor "
      "%.3g dB or deg%s%s\n",
      tuned, feasible, refused, least_slack,
      first_refusal.empty() ? "" : "; first refusal: ", first_refusal.c_str());
  RecordProperty("tuned", tuned);
  RecordProperty("refused", refused);
  EXPECT_GT(tuned, 0);
}

}  // namespace
}  // namespace hydroservo
