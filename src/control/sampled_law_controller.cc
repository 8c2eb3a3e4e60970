#include "control/sampled_law_controller.h"

#include <stdexcept>

#include "model/signal_names.h"

namespace hydroservo {
namespace {

bool ReadsPressure(LawKind k) {
  return k == LawKind::kStateFeedback || k == LawKind::kFeedbackLinearization;
}

}  // namespace

SampledLawController::SampledLawController(const MicrocontrollerLawOptions& o,
                                           const PotentiometerOptions& sensor, double half_stroke_m,
                                           double supply_pressure_pa, const Plant& plant,
                                           const PlantParameters* paper_plant)
    : period_s_(o.sample_period_s),
      sensor_(sensor, half_stroke_m),
      noise_(sensor.seed),
      law_(o, paper_plant, supply_pressure_pa),
      position_(RequireSignal(plant, signal_name::kPositionM, "the controller")),
      load_pressure_(ReadsPressure(o.law.kind)
                         ? RequireSignal(plant, signal_name::kLoadPressurePa,
                                         "controller kind " + ToString(o.law.kind))
                         : -1) {
  if (o.law.kind == LawKind::kFeedbackLinearization && paper_plant == nullptr)
    throw std::invalid_argument(
        "controller kind feedback_linearization inverts the paper plant's orifice: it needs "
        "[plant] kind = \"load_pressure\"");
}

double SampledLawController::Sample(long /*k*/, const ReferenceSample& r, const PlantSignals& y) {
  return law_.Sample(r, sensor_.Measure(y(position_), noise_),
                     load_pressure_ < 0 ? 0.0 : y(load_pressure_));
}

}  // namespace hydroservo
