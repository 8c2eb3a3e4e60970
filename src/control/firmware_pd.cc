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
}

std::int16_t FirmwarePd::ReferenceCounts(double reference_m) const {
  return static_cast<std::int16_t>(sensor_.Counts(sensor_.Voltage(reference_m)));
}

double FirmwarePd::Sample(double reference_m, std::int32_t measured_counts) {
  const int16_t u = hs_pid_step(&gains_.config, &state_, ReferenceCounts(reference_m),
                                static_cast<int16_t>(measured_counts));
  return delay_.Push(u * volts_per_count_);
}

}  // namespace hydroservo
