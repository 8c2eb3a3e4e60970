#pragma once
// Any plant linearized at a steady motion (steady_motion.h), from its automatic-differentiation
// Jacobian, and reduced to the transfer function from the valve command to the position.

#include <optional>
#include <string>

#include "linear/state_space.h"
#include "linear/transfer_function.h"
#include "model/steady_motion.h"

namespace hydroservo {

struct PlantLinearization {
  SteadyMotion point;
  /// The plant's states as deviations from the point, input the command (V), output the position
  /// (m).
  StateSpace model;
  TransferFunction full{Polynomial({0.0}), Polynomial({1.0})};  ///< position / command, m/V
  /// Set when the point sits on a valve edge, where the flow's slope differs on either side of
  /// the spool position: the model holds only for spool motion to one side. Says both gains.
  std::optional<std::string> one_sided;
};

/// @throws std::invalid_argument when the plant has no position_m state.
/// @throws std::runtime_error when the transfer function and the state space disagree (digits
///         lost to the states' spread of scales): refused rather than printed.
PlantLinearization LinearizePlant(const Plant& plant, const SteadyMotion& point);

}  // namespace hydroservo
