#include "control/continuous_law_controller.h"

#include <stdexcept>

#include "model/signal_names.h"

namespace hydroservo {
namespace {

// 1 uV: the integral's noise level, far below a PWM step (10 mV).
constexpr StateInfo kIntegral[] = {{"controller_integral_v", "V", 1e-6}};

}  // namespace

ContinuousLawController::ContinuousLawController(const LawOptions& o, const Plant& plant,
                                                 const PlantParameters* paper_plant)
    : o_(o),
      paper_plant_(paper_plant),
      integrates_(o.kind == LawKind::kPid && o.ki_v_per_m_s > 0.0),
      position_(RequireSignal(plant, signal_name::kPositionM, "the controller")),
      velocity_(RequireSignal(plant, signal_name::kVelocityMS, "the controller")),
      load_pressure_(o.kind == LawKind::kStateFeedback || o.kind == LawKind::kFeedbackLinearization
                         ? RequireSignal(plant, signal_name::kLoadPressurePa,
                                         "controller kind " + ToString(o.kind))
                         : -1) {
  if (o.kind == LawKind::kFeedbackLinearization && paper_plant == nullptr)
    throw std::invalid_argument(
        "controller kind feedback_linearization inverts the paper plant's orifice: it needs "
        "[plant] kind = \"load_pressure\"");
}

std::span<const StateInfo> ContinuousLawController::continuous_states() const {
  if (integrates_) return kIntegral;
  return {};
}

LawInput ContinuousLawController::Input(const ReferenceSample& r, const PlantSignals& y) const {
  return {r.value,      r.rate,       r.acceleration,
          y(position_), y(velocity_), load_pressure_ < 0 ? 0.0 : y(load_pressure_)};
}

double ContinuousLawController::Command(const ReferenceSample& r, const PlantSignals& y,
                                        std::span<const double> xc) const {
  const LawState state{integrates_ ? xc[0] : 0.0};
  return LawCommand(o_, paper_plant_, state, Input(r, y));
}

void ContinuousLawController::ContinuousDerivatives(const ReferenceSample& r, const PlantSignals& y,
                                                    std::span<const double> xc,
                                                    std::span<double> dxc) const {
  if (integrates_) dxc[0] = PidIntegralRate(o_, Input(r, y), xc[0]);
}

}  // namespace hydroservo
