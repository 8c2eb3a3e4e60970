// tune's result in words, from hand-built results: each branch of the search's summary and of
// the simulation check's summary and failure, as tune has printed them.

#include "report/tuning_text.h"

#include <cmath>

#include <gtest/gtest.h>

namespace hydroservo {
namespace {

SimulationCheck Check(bool step_run) {
  SimulationCheck c;
  c.ran = true;
  c.step_run = step_run;
  c.min_gain_margin_db = 6.0;
  c.raise_factor = std::pow(10.0, 6.0 / 40.0);
  return c;
}

const CheckFinding kPressCycle{
    CheckFinding::Run::kPressStroke, CheckFinding::Kind::kLimitCycle, 1.23e-5, 4.56, {}};
const CheckFinding kStepCycle{
    CheckFinding::Run::kStep, CheckFinding::Kind::kLimitCycle, 2e-5, 7.0, {}};

TEST(SimulationCheckText, ALimitCycleInsideTheBandPassesAndIsNamed) {
  SimulationCheck c = Check(true);
  c.verdict = CheckVerdict::kLimitCycle;
  c.tuned = {kPressCycle};
  c.raised = {kStepCycle};  // the tuned gains' cycle is the one named
  EXPECT_EQ(SimulationCheckSummary(c),
            "the tuned gains and every gain x1.41 (half the 6 dB gain-margin floor) on the "
            "scenario's step and the press stroke, each held 1 s at its end: none wider than the "
            "2 % settling band, but a limit cycle inside it (the press stroke ends in a sustained "
            "oscillation of 0.0123 mm at 4.56 Hz)");
  EXPECT_EQ(SimulationCheckFailure(c), "");
  c.tuned.clear();
  EXPECT_NE(SimulationCheckSummary(c).find("(with every gain x1.41, the scenario's step ends in a "
                                           "sustained oscillation of 0.02 mm at 7 Hz)"),
            std::string::npos)
      << SimulationCheckSummary(c);
}

TEST(SimulationCheckText, RaisedGainsThatOscillateFailTheCheck) {
  SimulationCheck c = Check(false);
  c.verdict = CheckVerdict::kRaisedGainsFail;
  c.raised = {{CheckFinding::Run::kPressStroke, CheckFinding::Kind::kOscillating, 2e-3, 10.0, {}}};
  EXPECT_EQ(SimulationCheckSummary(c),
            "the tuned gains and every gain x1.41 (half the 6 dB gain-margin floor) on the press "
            "stroke, each held 1 s at its end");
  EXPECT_EQ(SimulationCheckFailure(c),
            "by simulation, with every gain x1.41 (half the 6 dB gain-margin floor) the press "
            "stroke ends in a sustained oscillation of 2 mm at 10 Hz: the margins of the linear "
            "models do not hold on the nonlinear loop");
  c.quantization_limit_cycle = true;
  c.adc_bits = 8;
  c.stroke_m = 1.0;
  c.adc_step_m = 1.0 / 256.0;
  EXPECT_NE(SimulationCheckFailure(c).find("; within two steps of the position ADC (3.91 mm: "
                                           "[sensor] adc_bits = 8 over the 1000 mm stroke)"),
            std::string::npos)
      << SimulationCheckFailure(c);
}

TEST(SimulationCheckText, GainsTheFirmwareCannotHoldAreNotRun) {
  SimulationCheck c = Check(false);
  c.raised_fits = false;
  EXPECT_EQ(SimulationCheckSummary(c),
            "the tuned gains (every gain x1.41 does not fit the firmware's formats) on the press "
            "stroke, each held 1 s at its end: no sustained oscillation");
}

TEST(SimulationCheckText, ACheckThatDidNotRunHasNoWords) {
  TuningResult r{};
  EXPECT_EQ(SimulationCheckSummary(r.simulation_check), "");
  EXPECT_EQ(TuningInfeasibility(r), "");
  r.infeasibility = "gain margin 4.000 dB is below the floor 6 dB";
  EXPECT_EQ(TuningInfeasibility(r), r.infeasibility);
}

TEST(SearchSummary, SaysHowTheSearchEndedAndWhyNoGainsAreFeasible) {
  TuningResult r{};
  r.feasible = true;
  r.max_evaluations = 150;
  r.search_status = SearchStatus::kConvergedStep;
  EXPECT_EQ(SearchSummary(r), "the search converged");
  r.search_status = SearchStatus::kEvaluationLimit;
  EXPECT_EQ(SearchSummary(r), "the evaluation limit was reached");
  r.kept_best_within_floors = true;
  EXPECT_EQ(SearchSummary(r),
            "the evaluation limit was reached; the best point within the floors is kept");
  r.feasible = false;
  r.infeasibility = "gain margin 4.000 dB is below the floor 6 dB";
  EXPECT_EQ(SearchSummary(r),
            "no feasible gains within 150 evaluations: the limit was reached before the "
            "constraints were met; raise --max-evaluations");
  r.search_status = SearchStatus::kConvergedStep;  // COBYLA stops on its step, feasible or not
  EXPECT_EQ(SearchSummary(r).find("converged"), std::string::npos) << SearchSummary(r);
  r.infeasibility.clear();  // the margins met: the simulation check failed
  EXPECT_EQ(SearchSummary(r),
            "the margins are met on every linear model, but the simulation check fails");
  r.feasible = true;
  r.search_status = SearchStatus::kRoundoffLimited;
  r.search_error = "nlopt roundoff-limited";
  EXPECT_EQ(SearchSummary(r), "the search stopped: nlopt roundoff-limited");
}

}  // namespace
}  // namespace hydroservo
