// The paper's identification (section 2.3) run on the nonlinear model: open-loop sine tests at
// 1, 1.5, ..., 6 Hz, a third-order fit with the cylinder's integrator, validated on a multisine.

#include <cmath>

#include <gtest/gtest.h>

#include "identification/identify.h"
#include "io/record_from_signals.h"
#include "model/linearize.h"
#include "simulation/experiment.h"

namespace hydroservo {
namespace {

std::vector<IoRecord> RunExperiment(const Scenario& base, const ExperimentOptions& o) {
  std::vector<IoRecord> records;
  for (const ExperimentRun& run : PlanExperiment(base, o))
    records.push_back(RecordFromSignals(run.name, Simulate(run.scenario).signals));
  return records;
}

TEST(VirtualExperiment, SineTestsOnTheNonlinearModelGiveAThirdOrderModelNearItsLinearization) {
  const Scenario base = DefaultScenario();
  ExperimentOptions sine;
  for (double f = 1.0; f <= 6.0 + 1e-9; f += 0.5) sine.frequencies_hz.push_back(f);
  sine.periods = 5;
  sine.settle_s = 0.5;
  const std::vector<IoRecord> estimation = RunExperiment(base, sine);
  ExperimentOptions multisine = sine;
  multisine.kind = ExcitationKind::kMultisine;
  multisine.periods = 4;
  const IoRecord validation = RunExperiment(base, multisine).front();

  const IdentifyResult result = Identify(estimation, {{3, 0, true}, 0.5});
  const TransferFunction model = result.model.Normalized();
  const double validation_fit = FitPercent(validation.y, SimulateRecord(model, validation));
  std::printf("virtual experiment: %s, validation fit %.2f %%\n", model.ToString().c_str(),
              validation_fit);
  EXPECT_GT(validation_fit, 97.0);
  for (const FrfPoint& p : result.frf) EXPECT_LT(p.distortion_percent, 1.0);

  // Against the linearization at rest: the same low-frequency gain to a few %, the valve's pole
  // pair moved by the hydraulic resonance the third-order form leaves out.
  const Linearization lin = Linearize(std::get<PlantParameters>(base.plant), {});
  const double k_model = model.num().coefficient(0) / model.den().coefficient(1);
  EXPECT_NEAR(k_model / lin.velocity_gain_m_s_per_v, 1.0, 0.05);
  const double w_model = std::sqrt(model.den().coefficient(1));
  EXPECT_NEAR(w_model / std::get<PlantParameters>(base.plant).valve_natural_frequency_rad_s, 1.0,
              0.1);
}

}  // namespace
}  // namespace hydroservo
