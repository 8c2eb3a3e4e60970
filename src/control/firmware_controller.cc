#include "control/firmware_controller.h"

#include "model/signal_names.h"

namespace hydroservo {

FirmwareController::FirmwareController(const MicrocontrollerLawOptions& o,
                                       const PotentiometerOptions& sensor, double half_stroke_m,
                                       const Plant& plant)
    : period_s_(o.sample_period_s),
      sensor_(sensor, half_stroke_m),
      noise_(sensor.seed),
      firmware_(o, sensor_),
      position_(RequireSignal(plant, signal_name::kPositionM, "the firmware")) {}

double FirmwareController::Sample(long /*k*/, const ReferenceSample& r, const PlantSignals& y) {
  return firmware_.Sample(r.value, sensor_.MeasureCounts(y(position_), noise_));
}

}  // namespace hydroservo
