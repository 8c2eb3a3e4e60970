#pragma once
// The classical Runge-Kutta 4 (Boost.Odeint) at a fixed step, cut to land on the step's limit.

#include <cstddef>
#include <memory>

#include "simulation/stepper.h"

namespace hydroservo {

/// Steps the first state_count entries of the state alone (the plant's and the controller's
/// continuous states).
/// @pre fixed_step_s > 0; 1 <= state_count <= kMaxStates.
std::unique_ptr<Stepper> MakeRk4Stepper(double fixed_step_s, std::size_t state_count);

}  // namespace hydroservo
