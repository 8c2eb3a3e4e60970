#include "control/microcontroller_pd.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "control/continuous_pd.h"

namespace hydroservo {
namespace {

// A PWM duty of dac_bits bits plus a direction bit (the PIC's CCP module driving the valve
// amplifier): levels k * limit / (2^bits - 1) for |k| <= 2^bits - 1, so 0 V and +-limit are exact.
double PwmStep(const MicrocontrollerPdOptions& o) {
  return o.output_limit_v / static_cast<double>((1L << o.dac_bits) - 1);
}

// Saturates, then rounds to the nearest level (half away from zero); step 0: no quantization.
double Quantize(double limit_v, double step_v, double command_v) {
  const double u = std::clamp(command_v, -limit_v, limit_v);
  if (step_v == 0.0) return u;
  const double level = static_cast<double>(static_cast<long>(std::abs(u) / step_v + 0.5));
  return std::copysign(level * step_v, u);
}

}  // namespace

void MicrocontrollerPdOptions::Validate() const {
  ContinuousPdOptions{kp_v_per_m, kd_v_s_per_m, output_limit_v}.Validate();
  if (!(sample_period_s > 0.0) || !std::isfinite(sample_period_s))
    throw std::invalid_argument(
        fmt::format("controller sample_period_s = {:g} must be > 0", sample_period_s));
  if (delay_samples < 0 || delay_samples > 1000)
    throw std::invalid_argument(
        fmt::format("controller delay_samples = {} must be in [0, 1000]", delay_samples));
  if (dac_bits < 0 || dac_bits > 24)
    throw std::invalid_argument(
        fmt::format("controller dac_bits = {} must be in [0, 24] (0: no quantization)", dac_bits));
  if (!(derivative_filter_time_constant_s >= 0.0) ||
      !std::isfinite(derivative_filter_time_constant_s))
    throw std::invalid_argument(
        fmt::format("controller derivative_filter_time_constant_s = {:g} must be >= 0",
                    derivative_filter_time_constant_s));
}

MicrocontrollerPdState MakeMicrocontrollerPdState(const MicrocontrollerPdOptions& o) {
  MicrocontrollerPdState s;
  s.filter_pole = o.derivative_filter_time_constant_s > 0.0
                      ? std::exp(-o.sample_period_s / o.derivative_filter_time_constant_s)
                      : 0.0;
  s.inverse_period_hz = 1.0 / o.sample_period_s;
  s.pwm_step_v = o.dac_bits == 0 ? 0.0 : PwmStep(o);
  s.delay = DelayLine(o.delay_samples);
  return s;
}

double QuantizeCommand(const MicrocontrollerPdOptions& o, double command_v) {
  return Quantize(o.output_limit_v, o.dac_bits == 0 ? 0.0 : PwmStep(o), command_v);
}

double MicrocontrollerPdSample(const MicrocontrollerPdOptions& o, MicrocontrollerPdState& s,
                               double reference_m, double measured_position_m) {
  if (s.started) {
    const double raw_m_s = (measured_position_m - s.previous_position_m) * s.inverse_period_hz;
    s.filtered_velocity_m_s =
        s.filter_pole * s.filtered_velocity_m_s + (1.0 - s.filter_pole) * raw_m_s;
  }
  s.started = true;
  s.previous_position_m = measured_position_m;
  const double wanted_v =
      o.kp_v_per_m * (reference_m - measured_position_m) - o.kd_v_s_per_m * s.filtered_velocity_m_s;
  return s.delay.Push(Quantize(o.output_limit_v, s.pwm_step_v, wanted_v));
}

}  // namespace hydroservo
