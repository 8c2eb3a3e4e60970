#pragma once
// Shampine's 4th-order Rosenbrock method (rosenbrock4.h) on the state Jacobian, with PI step
// control and a sliver of a step across a kink of the right-hand side.

#include <memory>

#include "simulation/solver_options.h"
#include "simulation/stepper.h"

namespace hydroservo {

/// `kink_step_s`: the longest step across a kink (Plant::KinkValue).
/// @pre options are valid; atol has one entry per integrated state.
std::unique_ptr<Stepper> MakeRosenbrockStepper(const SolverOptions& options,
                                               const StateVector& atol, double kink_step_s);

}  // namespace hydroservo
