#pragma once
// Software in the loop: the simulator's microcontroller running the firmware's C code as it is.

#include <cstddef>
#include <cstdint>
#include <optional>

#include "control/delay_line.h"
#include "control/discrete_state.h"
#include "control/firmware_gains.h"
#include "control/processor_load.h"
#include "control/sampled_law.h"
#include "mcu/avr_targets.h"
#include "sensors/potentiometer.h"

namespace hydroservo {

class FirmwarePd {
 public:
  /// The firmware's PID with the sampled law's gains (engineering units), sample period, output
  /// limit, delay and PWM bits; its step runs on the host or, for firmware_target kAtmega328p,
  /// on the emulated ATmega328P (the ELF firmware_elf, or the build's own when empty), booted on
  /// `targets`, which must outlive this.
  /// @pre targets is given for kAtmega328p (std::logic_error otherwise).
  /// @throws std::invalid_argument when there is no ADC or PWM quantization, FirmwareGainError
  ///         when a gain does not fit the firmware's formats, and as AvrTargets::Boot does.
  /// Declares its states in `layout`: on the host the firmware's hs_pid_state (firmware_started,
  /// firmware_y_prev_counts, firmware_v_q8, firmware_i_q18, firmware_v_rem_q20, integers held
  /// exactly), then the delay line's. On the emulated MCU the firmware's state stays in its RAM,
  /// outside the run's DiscreteState: such a run cannot be checkpointed or reset by it.
  FirmwarePd(const MicrocontrollerLawOptions& o, const Potentiometer& sensor,
             DiscreteStateLayout& layout, AvrTargets* targets = nullptr);

  /// One sample on the state x: the reference (m) as the firmware's counts, the ADC reading, the
  /// firmware's step, the PWM counts as volts through the delay line. Returns the command applied
  /// now.
  double Sample(DiscreteState& x, double reference_m, std::int32_t measured_counts) const;
  std::optional<double> NextCommand(const DiscreteState& x) const { return delay_.Next(x); }
  const FirmwareGains& gains() const { return gains_; }
  /// The reference in ADC counts, as the host would send it.
  std::int32_t ReferenceCounts(double reference_m) const;
  /// The cycles the emulated processor ran per sample; none when the step runs on the host.
  std::optional<ProcessorLoad> processor_load() const;

 private:
  const Potentiometer& sensor_;
  FirmwareGains gains_;
  double volts_per_count_;
  AvrTarget* avr_ = nullptr;  // null: the step runs on the host (software in the loop)
  // The emulator's counters, which the MCU's samples advance (not part of the control state).
  mutable ProcessorLoad load_;
  std::size_t pid_state_;  // the first of hs_pid_state's five fields (host only)
  DelayLine delay_;
};

}  // namespace hydroservo
