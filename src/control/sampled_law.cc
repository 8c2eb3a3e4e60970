#include "control/sampled_law.h"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "control/firmware_gains.h"
#include "control/microcontroller_pd.h"

namespace hydroservo {

void MicrocontrollerLawOptions::Validate() const {
  law.Validate();
  SampleTiming::Validate();
  if (firmware)
    if (const std::optional<FirmwareObstacle> o = FindFirmwareObstacle(*this))
      throw std::invalid_argument("controller firmware = true, but " + o->Message(false));
  RequireFirmwareForTarget(firmware, firmware_target);
  if (pressure_adc_bits < 0 || pressure_adc_bits > 24)
    throw std::invalid_argument(
        fmt::format("controller pressure_adc_bits = {} must be in [0, 24] (0: no quantization)",
                    pressure_adc_bits));
}

MicrocontrollerLawOptions AsLaw(const MicrocontrollerPdOptions& pd) {
  MicrocontrollerLawOptions o;
  o.law.kind = LawKind::kPid;
  o.law.kp_v_per_m = pd.kp_v_per_m;
  o.law.ki_v_per_m_s = 0.0;
  o.law.kd_v_s_per_m = pd.kd_v_s_per_m;
  o.law.output_limit_v = pd.output_limit_v;
  o.timing() = pd.timing();
  o.firmware = pd.firmware;
  o.firmware_target = pd.firmware_target;
  o.firmware_elf = pd.firmware_elf;
  return o;
}

SampledLaw::SampledLaw(const MicrocontrollerLawOptions& o, const PlantParameters* p,
                       double pressure_full_scale_pa, DiscreteStateLayout& layout)
    : o_(o),
      p_(p),
      integral_(o.law.kind == LawKind::kPid
                    ? std::optional(layout.Declare("pid_integral_v", "V", LawState{}.integral_v))
                    : std::nullopt),
      velocity_(o.sample_period_s, o.derivative_filter_time_constant_s, layout),
      delay_(o.delay_samples, layout),
      pwm_step_v_(PwmStepVolts(o.dac_bits, o.law.output_limit_v)),
      pressure_step_pa_(o.pressure_adc_bits == 0
                            ? 0.0
                            : 2.0 * pressure_full_scale_pa / std::ldexp(1.0, o.pressure_adc_bits)) {
}

double SampledLaw::Sample(DiscreteState& x, const ReferenceSample& r, double measured_position_m,
                          double load_pressure_pa) const {
  const double pressure =
      pressure_step_pa_ == 0.0
          ? load_pressure_pa
          : std::round(load_pressure_pa / pressure_step_pa_) * pressure_step_pa_;
  const LawInput in{r.value,
                    r.rate,
                    r.acceleration,
                    measured_position_m,
                    velocity_.Update(x, measured_position_m),
                    pressure};
  LawState state;
  if (integral_) state.integral_v = x.values[*integral_];
  const double u = SampleLaw(o_.law, p_, state, in, o_.sample_period_s);
  if (integral_) x.values[*integral_] = state.integral_v;
  return delay_.Push(x, QuantizeVolts(o_.law.output_limit_v, pwm_step_v_, u));
}

}  // namespace hydroservo
