#include "control/controller.h"

#include <stdexcept>

#include <fmt/format.h>

namespace hydroservo {

int RequireSignal(const Plant& plant, std::string_view signal, std::string_view needed_by) {
  const int i = plant.SignalIndex(signal);
  if (i < 0)
    throw std::invalid_argument(fmt::format(
        "{} needs the plant signal {}, which the {} plant lacks", needed_by, signal, plant.kind()));
  return i;
}

}  // namespace hydroservo
