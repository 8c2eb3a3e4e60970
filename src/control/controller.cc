#include "control/controller.h"

#include <stdexcept>

#include <fmt/format.h>

namespace hydroservo {

double Controller::Sample(long /*k*/, const ReferenceSample& /*r*/, const PlantSignals& /*y*/) {
  throw std::logic_error("a continuous controller has no periodic update");
}

double Controller::Command(const ReferenceSample& /*r*/, const PlantSignals& /*y*/,
                           std::span<const double> /*xc*/) const {
  throw std::logic_error("a sampled controller has no continuous command");
}

void Controller::ContinuousDerivatives(const ReferenceSample& /*r*/, const PlantSignals& /*y*/,
                                       std::span<const double> /*xc*/,
                                       std::span<double> /*dxc*/) const {}

int RequireSignal(const Plant& plant, std::string_view signal, std::string_view needed_by) {
  const int i = plant.SignalIndex(signal);
  if (i < 0)
    throw std::invalid_argument(fmt::format(
        "{} needs the plant signal {}, which the {} plant lacks", needed_by, signal, plant.kind()));
  return i;
}

}  // namespace hydroservo
