#pragma once
// The microcontroller running a control law: the potentiometer and its ADC in front of the
// sampled law (control/sampled_law.h).

#include <cstddef>

#include "control/sampled_controller.h"
#include "control/sampled_law.h"
#include "sensors/potentiometer.h"

namespace hydroservo {

/// Its discrete state: the law's (control/sampled_law.h) and the potentiometer's noise generator.
class SampledLawController final : public SampledController {
 public:
  /// `paper_plant`: the load-pressure plant's parameters, null for another plant (feedback
  /// linearization, which inverts the paper's orifice, is then refused).
  /// @throws std::invalid_argument when the plant lacks a signal the law reads.
  SampledLawController(const MicrocontrollerLawOptions& o, const PotentiometerOptions& sensor,
                       double half_stroke_m, double supply_pressure_pa, const Plant& plant,
                       const PlantParameters* paper_plant);

  double sample_period_s() const override { return period_s_; }
  double Sample(long k, const ReferenceSample& r, const PlantSignals& y,
                DiscreteState& x) const override;
  std::optional<double> NextCommand(const DiscreteState& x) const override {
    return law_.NextCommand(x);
  }

 private:
  double period_s_;
  Potentiometer sensor_;
  std::size_t noise_;
  SampledLaw law_;
  int position_;
  int load_pressure_;  // -1 when the law does not read it
};

}  // namespace hydroservo
