#pragma once
// Dormand-Prince 5(4) (Boost.Odeint) with per-state tolerances, PI step control and its 4th-order
// dense output; optionally with the spool in closed form.

#include <memory>

#include "simulation/solver_options.h"
#include "simulation/stepper.h"

namespace hydroservo {

/// @pre options are valid; atol has one entry per integrated state (0 past them).
std::unique_ptr<Stepper> MakeDopri5Stepper(const SolverOptions& options, const StateVector& atol);

}  // namespace hydroservo
