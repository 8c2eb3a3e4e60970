#include "control/firmware_pd.h"

#include <cmath>
#include <stdexcept>

namespace hydroservo {

FirmwarePd::FirmwarePd(const MicrocontrollerLawOptions& o, const Potentiometer& sensor)
    : sensor_(sensor), delay_(o.delay_samples) {
  const FirmwareScaling scaling = LoopScaling(o, sensor);
  volts_per_count_ = scaling.volts_per_count;
  gains_ = ConvertGains(o.law.kp_v_per_m, o.law.ki_v_per_m_s, o.law.kd_v_s_per_m,
                        o.derivative_filter_time_constant_s, scaling);
  hs_pid_init(&state_);
  if (o.firmware_target == FirmwareTarget::kAtmega328p) {
    const std::string elf = o.firmware_elf.empty() ? DefaultAvrFirmwarePath() : o.firmware_elf;
    avr_ = std::make_unique<AvrTarget>(elf, gains_.config, o.sample_period_s);
    load_.mcu = "atmega328p";
    load_.clock_hz = avr_->clock_hz();
    load_.period_cycles = avr_->period_cycles();
  }
}

std::optional<ProcessorLoad> FirmwarePd::processor_load() const {
  if (!avr_) return std::nullopt;
  return load_;
}

std::int32_t FirmwarePd::ReferenceCounts(double reference_m) const {
  return sensor_.Counts(sensor_.Voltage(reference_m));
}

double FirmwarePd::Sample(double reference_m, std::int32_t measured_counts) {
  int16_t u = 0;
  if (avr_) {
    // The ATmega328P's 10-bit ADC (the reader refuses another), so its counts fit 16 bits.
    const AvrSample s = avr_->Sample(static_cast<std::int16_t>(measured_counts),
                                     static_cast<std::int16_t>(ReferenceCounts(reference_m)));
    load_.Add(s.busy_cycles, s.latency_cycles);
    u = s.command_counts;
  } else {
    // Counts of at most 16 bits (LoopScaling refuses a wider ADC).
    u = hs_pid_step(&gains_.config, &state_,
                    static_cast<std::uint16_t>(ReferenceCounts(reference_m)),
                    static_cast<std::uint16_t>(measured_counts));
  }
  return delay_.Push(u * volts_per_count_);
}

}  // namespace hydroservo
