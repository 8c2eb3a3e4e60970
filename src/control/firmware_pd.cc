#include "control/firmware_pd.h"

#include <cmath>
#include <stdexcept>

namespace hydroservo {
namespace {

// hs_pid_state's fields as discrete states, in this order: each an integer a double holds exactly.
std::size_t DeclarePidState(DiscreteStateLayout& layout) {
  hs_pid_state s;
  hs_pid_init(&s);
  const std::size_t first = layout.Declare("firmware_started", "1", s.started);
  layout.Declare("firmware_y_prev_counts", "counts", s.y_prev);
  layout.Declare("firmware_v_q8", "Q8 counts/sample", s.v_q8);
  layout.Declare("firmware_i_q18", "Q18 counts", s.i_q18);
  layout.Declare("firmware_v_rem_q20", "Q20 counts/sample", s.v_rem_q20);
  return first;
}

hs_pid_state Unpack(const double* v) {
  hs_pid_state s;
  s.started = static_cast<std::uint8_t>(v[0]);
  s.y_prev = static_cast<std::uint16_t>(v[1]);
  s.v_q8 = static_cast<std::int32_t>(v[2]);
  s.i_q18 = static_cast<std::int32_t>(v[3]);
  s.v_rem_q20 = static_cast<std::int16_t>(v[4]);
  return s;
}

void Pack(const hs_pid_state& s, double* v) {
  v[0] = s.started;
  v[1] = s.y_prev;
  v[2] = s.v_q8;
  v[3] = s.i_q18;
  v[4] = s.v_rem_q20;
}

}  // namespace

FirmwarePd::FirmwarePd(const MicrocontrollerLawOptions& o, const Potentiometer& sensor,
                       DiscreteStateLayout& layout, AvrTargets* targets)
    : sensor_(sensor),
      pid_state_(o.firmware_target == FirmwareTarget::kHost ? DeclarePidState(layout) : 0),
      delay_(o.delay_samples, layout) {
  const FirmwareScaling scaling = LoopScaling(o, sensor);
  volts_per_count_ = scaling.volts_per_count;
  gains_ = ConvertGains(o.law.kp_v_per_m, o.law.ki_v_per_m_s, o.law.kd_v_s_per_m,
                        o.derivative_filter_time_constant_s, scaling);
  if (o.firmware_target == FirmwareTarget::kAtmega328p) {
    const std::string elf = o.firmware_elf.empty() ? DefaultAvrFirmwarePath() : o.firmware_elf;
    if (targets == nullptr)
      throw std::logic_error("FirmwarePd: the ATmega328P target needs the AvrTargets to boot on");
    avr_ = &targets->Boot(elf, gains_.config, o.sample_period_s);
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

double FirmwarePd::Sample(DiscreteState& x, double reference_m,
                          std::int32_t measured_counts) const {
  int16_t u = 0;
  if (avr_) {
    // The ATmega328P's 10-bit ADC (the reader refuses another), so its counts fit 16 bits.
    const AvrSample s = avr_->Sample(static_cast<std::int16_t>(measured_counts),
                                     static_cast<std::int16_t>(ReferenceCounts(reference_m)));
    load_.Add(s.busy_cycles, s.latency_cycles);
    u = s.command_counts;
  } else {
    // Counts of at most 16 bits (LoopScaling refuses a wider ADC).
    double* const fields = x.values.data() + pid_state_;
    hs_pid_state state = Unpack(fields);
    u = hs_pid_step(&gains_.config, &state,
                    static_cast<std::uint16_t>(ReferenceCounts(reference_m)),
                    static_cast<std::uint16_t>(measured_counts));
    Pack(state, fields);
  }
  return delay_.Push(x, u * volts_per_count_);
}

}  // namespace hydroservo
