#include "control/firmware_controller.h"

#include <random>

#include "model/signal_names.h"

namespace hydroservo {

FirmwareController::FirmwareController(const MicrocontrollerLawOptions& o,
                                       const PotentiometerOptions& sensor, double half_stroke_m,
                                       const Plant& plant, AvrTargets* targets)
    : period_s_(o.sample_period_s),
      sensor_(sensor, half_stroke_m),
      noise_(layout().DeclareNoise(std::mt19937_64(sensor.seed))),
      firmware_(o, sensor_, layout(), targets),
      position_(RequireSignal(plant, signal_name::kPositionM, "the firmware")) {}

double FirmwareController::Sample(long /*k*/, const ReferenceSample& r, const PlantSignals& y,
                                  DiscreteState& x) const {
  return firmware_.Sample(x, r.value, sensor_.MeasureCounts(y(position_), x.noise[noise_]));
}

}  // namespace hydroservo
