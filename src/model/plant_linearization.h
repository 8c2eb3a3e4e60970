#pragma once
// Any plant linearized at a steady motion (steady_motion.h), from its automatic-differentiation
// Jacobian, and reduced to the transfer function from the valve command to the position, the
// piston force or a chamber pressure.

#include <optional>
#include <span>
#include <string>
#include <string_view>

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

/// An output a linearization is taken to (`analyze --output`, Python's linearize): a plant signal
/// that is a state or linear in the states.
struct LinearOutput {
  std::string_view name;    ///< as --output spells it: "force"
  std::string_view signal;  ///< the plant's signal: "piston_force_n"
  std::string_view unit;    ///< of the signal: "N"
  std::string_view what;    ///< in words: "piston force"
};

/// position, force (A1 P1 - A2 P2; A P_L on the paper's plant), cap_pressure, rod_pressure,
/// load_pressure (P_L = P1 - P2 on the two-chamber plant).
std::span<const LinearOutput> LinearOutputs();

/// @throws std::invalid_argument when the plant has no position_m state.
/// @throws std::runtime_error when the transfer function and the state space disagree (digits
///         lost to the states' spread of scales): refused rather than printed.
PlantLinearization LinearizePlant(const Plant& plant, const SteadyMotion& point);

/// The transfer function from the command (V) to a signal at the linearization's point: lin.model
/// with its output row C the signal's gradient in the states (central differences, exact for a
/// signal linear in them). A state the signal neither reads nor feeds back to (the position, for a
/// force with no spring and no position-dependent load) is dropped first: its integrator would
/// otherwise stand as a pole at rounding distance from the zero at s = 0 that cancels it.
/// @throws std::invalid_argument when the plant has no signal of that name.
/// @throws std::runtime_error as LinearizePlant when the conversion loses digits.
TransferFunction OutputTransfer(const Plant& plant, const PlantLinearization& lin,
                                std::string_view signal);

}  // namespace hydroservo
