#pragma once
// SUNDIALS CVODE's variable-order BDF (Newton iteration, dense linear solver, the plant's
// automatic-differentiation Jacobian) as a Stepper: CVODE takes its own steps (CV_ONE_STEP), and
// the driver reads them through CVODE's interpolant, clipped to the driver's limits. The
// witnesses are the driver's, not CVODE root functions, so that one rule decides every method's
// events. A step that does not continue CVODE's trajectory (a reset map, a new command, a cut)
// restarts it there (CVodeReInit), since the right-hand side jumps.

#include <memory>

#include "simulation/solver_options.h"
#include "simulation/stepper.h"

namespace hydroservo {

/// `state_count`: the integrated states, the plant's then the controller's.
/// @pre options are valid; atol has one entry per integrated state.
std::unique_ptr<Stepper> MakeBdfStepper(const SolverOptions& options, const StateVector& atol,
                                        std::size_t state_count);

}  // namespace hydroservo
