#include "control/firmware_controller.h"

namespace hydroservo {

FirmwareController::FirmwareController(const MicrocontrollerLawOptions& o,
                                       const PotentiometerOptions& sensor, double half_stroke_m,
                                       const Plant& plant)
    : period_s_(o.sample_period_s),
      sensor_(sensor, half_stroke_m),
      noise_(sensor.seed),
      firmware_({o.law.kp_v_per_m, o.law.ki_v_per_m_s, o.law.kd_v_s_per_m,
                 o.derivative_filter_time_constant_s, o.sample_period_s, o.law.output_limit_v,
                 o.delay_samples, o.dac_bits},
                sensor_),
      position_(RequireSignal(plant, "position_m", "the firmware")) {}

double FirmwareController::Sample(long /*k*/, const ReferenceSample& r, const PlantSignals& y) {
  return firmware_.Sample(r.value, sensor_.MeasureCounts(y(position_), noise_));
}

}  // namespace hydroservo
