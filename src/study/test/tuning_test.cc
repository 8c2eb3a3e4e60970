#include "study/tuning.h"

#include <gtest/gtest.h>

namespace hydroservo {
namespace {

TEST(Tuning, LowersTheItaeAndKeepsTheMargins) {
  for (const char* controller : {"pd", "pid"}) {
    TuningOptions o;
    o.controller = controller;
    o.min_gain_margin_db = 8.0;
    o.min_phase_margin_deg = 50.0;
    const TuningResult r = Tune(DefaultScenario(), o);
    EXPECT_LT(r.objective, 0.8 * r.initial_objective) << controller;
    EXPECT_GE(r.gain_margin_db, 8.0 - 0.05) << controller;
    EXPECT_GE(r.phase_margin_deg, 50.0 - 0.5) << controller;
    // Deterministic: the same search gives the same gains.
    const TuningResult again = Tune(DefaultScenario(), o);
    EXPECT_EQ(again.kp_v_per_m, r.kp_v_per_m);
  }
  TuningOptions bad;
  bad.controller = "lqr";
  EXPECT_THROW(Tune(DefaultScenario(), bad), std::invalid_argument);
}

}  // namespace
}  // namespace hydroservo
