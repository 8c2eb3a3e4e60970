#include "control/microcontroller_pd.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "control/continuous_pd.h"

namespace hydroservo {

const char* ToString(FirmwareTarget t) {
  return t == FirmwareTarget::kHost ? "host" : "atmega328p";
}

void RequireFirmwareForTarget(bool firmware, FirmwareTarget t) {
  if (t != FirmwareTarget::kHost && !firmware)
    throw std::invalid_argument(fmt::format(
        "controller target = \"{}\" runs the firmware on the emulated MCU: it needs firmware = "
        "true",
        ToString(t)));
}

double PwmStepVolts(int dac_bits, double limit_v) {
  return dac_bits == 0 ? 0.0 : limit_v / static_cast<double>((1L << dac_bits) - 1);
}

double QuantizeVolts(double limit_v, double step_v, double command_v) {
  const double u = std::clamp(command_v, -limit_v, limit_v);
  if (step_v == 0.0) return u;
  const double level = static_cast<double>(static_cast<long>(std::abs(u) / step_v + 0.5));
  return std::copysign(level * step_v, u);
}

void MicrocontrollerPdOptions::Validate() const {
  ContinuousPdOptions{kp_v_per_m, kd_v_s_per_m, output_limit_v}.Validate();
  SampleTiming::Validate();
  RequireFirmwareForTarget(firmware, firmware_target);
}

}  // namespace hydroservo
