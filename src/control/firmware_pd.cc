#include "control/firmware_pd.h"

#include <cmath>
#include <stdexcept>

namespace hydroservo {

FirmwarePd::FirmwarePd(const Gains& g, const Potentiometer& sensor)
    : sensor_(sensor), delay_(g.delay_samples) {
  if (sensor.options().adc_bits == 0 || g.dac_bits == 0)
    throw std::invalid_argument(
        "controller firmware = true needs adc_bits > 0 and dac_bits > 0: the firmware works in "
        "counts");
  const int out_max = (1 << g.dac_bits) - 1;
  volts_per_count_ = g.output_limit_v / out_max;
  gains_ = ConvertGains(g.kp_v_per_m, g.ki_v_per_m_s, g.kd_v_s_per_m,
                        g.derivative_filter_time_constant_s,
                        {sensor.resolution_m(), volts_per_count_, g.sample_period_s, out_max});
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
