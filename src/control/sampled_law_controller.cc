#include "control/sampled_law_controller.h"

#include <random>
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
      noise_(layout().DeclareNoise(std::mt19937_64(sensor.seed))),
      law_(o, paper_plant, supply_pressure_pa, layout()),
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

double SampledLawController::Sample(long /*k*/, const ReferenceSample& r, const PlantSignals& y,
                                    DiscreteState& x) const {
  return law_.Sample(x, r, sensor_.Measure(y(position_), x.noise[noise_]),
                     load_pressure_ < 0 ? 0.0 : y(load_pressure_));
}

}  // namespace hydroservo
