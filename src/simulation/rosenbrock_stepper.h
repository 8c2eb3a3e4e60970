#pragma once
// Shampine's 4th-order Rosenbrock method (rosenbrock4.h) on the state Jacobian, with PI step
// control and a sliver of a step across a kink of the right-hand side.

#include <cstddef>
#include <memory>

#include "simulation/solver_options.h"
#include "simulation/stepper.h"

namespace hydroservo {

/// `kink_step_s`: the longest step across a kink (Plant::KinkValue). Steps the first state_count
/// entries of the state alone (the plant's and the controller's continuous states).
/// @pre options are valid; atol has one entry per integrated state;
///      1 <= state_count <= kMaxStates.
std::unique_ptr<Stepper> MakeRosenbrockStepper(const SolverOptions& options,
                                               const StateVector& atol, std::size_t state_count,
                                               double kink_step_s);

}  // namespace hydroservo
