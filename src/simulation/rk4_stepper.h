#pragma once
// The classical Runge-Kutta 4 (Boost.Odeint) at a fixed step, cut to land on the step's limit.

#include <memory>

#include "simulation/stepper.h"

namespace hydroservo {

/// @pre fixed_step_s > 0.
std::unique_ptr<Stepper> MakeRk4Stepper(double fixed_step_s);

}  // namespace hydroservo
