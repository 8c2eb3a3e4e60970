#pragma once
// The firmware in the loop on the ADC's counts of the potentiometer: its fixed-point C code on
// the host (software in the loop) or its ELF on the emulated ATmega328P (processor in the loop).

#include <cstddef>

#include "control/firmware_pd.h"
#include "control/sampled_controller.h"
#include "control/sampled_law.h"
#include "sensors/potentiometer.h"

namespace hydroservo {

/// Its discrete state: the firmware's (control/firmware_pd.h) and the potentiometer's noise.
class FirmwareController final : public SampledController {
 public:
  /// `targets` as FirmwarePd takes them.
  /// @throws std::invalid_argument as FirmwarePd does, or when the plant has no position_m.
  FirmwareController(const MicrocontrollerLawOptions& o, const PotentiometerOptions& sensor,
                     double half_stroke_m, const Plant& plant, AvrTargets* targets = nullptr);

  double sample_period_s() const override { return period_s_; }
  double Sample(long k, const ReferenceSample& r, const PlantSignals& y,
                DiscreteState& x) const override;
  std::optional<double> NextCommand(const DiscreteState& x) const override {
    return firmware_.NextCommand(x);
  }
  std::optional<ProcessorLoad> processor_load() const override {
    return firmware_.processor_load();
  }

 private:
  double period_s_;
  Potentiometer sensor_;  // before firmware_, which refers to it
  std::size_t noise_;
  FirmwarePd firmware_;
  int position_;
};

}  // namespace hydroservo
