#pragma once
// What every controller reads: the setpoint at an instant and the plant's signals. A controller
// is either sampled (control/sampled_controller.h: a periodic discrete update, its command held
// in between) or continuous (control/continuous_controller.h: evaluated with the plant, its
// states integrated with the plant's); the simulator holds one of the two.

#include <string_view>

#include "model/plant.h"

namespace hydroservo {

/// The setpoint at an instant, with its first two derivatives for feedforward. A position (m) in
/// closed loop; the command itself (V) for the open-loop controller.
struct ReferenceSample {
  double value;
  double rate;
  double acceleration;
};

/// The index of a plant signal a controller or sensor needs.
/// @throws std::invalid_argument naming the controller, the signal and the plant's kind.
int RequireSignal(const Plant& plant, std::string_view signal, std::string_view needed_by);

}  // namespace hydroservo
