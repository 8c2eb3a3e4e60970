#pragma once
// Dormand-Prince 5(4) (Boost.Odeint) with per-state tolerances, PI step control and its 4th-order
// dense output; optionally with the spool in closed form.

#include <cstddef>
#include <memory>

#include "simulation/solver_options.h"
#include "simulation/stepper.h"

namespace hydroservo {

/// Steps the first state_count entries of the state alone (the plant's and the controller's
/// continuous states).
/// @pre options are valid; atol has one entry per integrated state (0 past them);
///      1 <= state_count <= kMaxStates.
std::unique_ptr<Stepper> MakeDopri5Stepper(const SolverOptions& options, const StateVector& atol,
                                           std::size_t state_count);

}  // namespace hydroservo
