#pragma once
// Software in the loop: the simulator's microcontroller running the firmware's C code as it is.

#include <cstdint>
#include <memory>
#include <optional>

#include "control/delay_line.h"
#include "control/firmware_gains.h"
#include "control/processor_load.h"
#include "control/sampled_law.h"
#include "mcu/avr_target.h"
#include "sensors/potentiometer.h"

namespace hydroservo {

class FirmwarePd {
 public:
  /// The firmware's PID with the sampled law's gains (engineering units), sample period, output
  /// limit, delay and PWM bits; its step runs on the host or, for firmware_target kAtmega328p,
  /// on the emulated ATmega328P (the ELF firmware_elf, or the build's own when empty).
  /// @throws std::invalid_argument when there is no ADC or PWM quantization, FirmwareGainError
  ///         when a gain does not fit the firmware's formats, and as AvrTarget does.
  FirmwarePd(const MicrocontrollerLawOptions& o, const Potentiometer& sensor);

  /// One sample: the reference (m) as the firmware's counts, the ADC reading, the firmware's
  /// step, the PWM counts as volts through the delay line. Returns the command applied now.
  double Sample(double reference_m, std::int32_t measured_counts);
  std::optional<double> NextCommand() const { return delay_.Next(); }
  const FirmwareGains& gains() const { return gains_; }
  /// The reference in ADC counts, as the host would send it.
  std::int32_t ReferenceCounts(double reference_m) const;
  /// The cycles the emulated processor ran per sample; none when the step runs on the host.
  std::optional<ProcessorLoad> processor_load() const;

 private:
  const Potentiometer& sensor_;
  FirmwareGains gains_;
  double volts_per_count_;
  hs_pid_state state_;
  std::unique_ptr<AvrTarget> avr_;  // null: the step runs on the host (software in the loop)
  ProcessorLoad load_;
  DelayLine delay_;
};

}  // namespace hydroservo
