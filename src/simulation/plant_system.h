#pragma once
// The right-hand side every stepper integrates: the plant in its current mode under the command
// law of the interval, the controller's continuous states after the plant's.

#include <array>
#include <cstddef>

#include "model/plant.h"
#include "model/spool_valve.h"
#include "simulation/command_law.h"
#include "simulation/solver_options.h"

namespace hydroservo {

/// The system x' = f(t, x) of one integration interval, owned by the driver (PlantIntegrator),
/// which sets the law, the mode and the step's start; steppers only evaluate it.
struct PlantSystem {
  const Plant* plant = nullptr;
  std::size_t integrated_states = 0;  ///< the plant's and the controller's continuous states
  const CommandLaw* law = nullptr;
  PlantMode mode = 0;
  SolverCounters* counters = nullptr;
  /// The spool in closed form (SolverOptions::spool_in_closed_form), else nullptr. Its states
  /// then have derivative 0 in the steps (so no error either) and are carried from the step's
  /// start, step_start_s, in closed form instead.
  const SpoolValve* closed_spool = nullptr;
  std::array<std::size_t, 2> spool_states{};
  double step_start_s = 0.0;

  /// Under a held command with the spool in closed form.
  bool SpoolClosed() const { return closed_spool && !law->varies(); }
  /// The spool of `state`, which is the step's start spool (its derivative is 0 in the steps),
  /// carried to time_s.
  void AdvanceSpool(StateVector& state, double time_s) const {
    closed_spool->Advance(state, law->held_v, mode, time_s - step_start_s);
  }

  void operator()(double time_s, const StateVector& state, StateVector& deriv) const {
    ++counters->rhs_evaluations;
    // Every entry past the plant's is 0 unless the controller's, so that the derivative is a
    // whole vector whoever reads it (no stepper reads past the integrated states). Zeroing all
    // kMaxStates first (which the plant then overwrites) is a few stores; zeroing only the tail,
    // of a length known at run time, was a memset call per evaluation.
    deriv.fill(0.0);
    if (SpoolClosed()) {
      counters->spool_in_closed_form = true;
      StateVector q = state;
      AdvanceSpool(q, time_s);
      plant->Derivatives(time_s, q, law->held_v, mode, deriv);
      for (std::size_t j : spool_states) deriv[j] = 0.0;
    } else {
      plant->Derivatives(time_s, state, law->Command(time_s, state, mode), mode, deriv);
    }
    law->ControllerDerivatives(time_s, state, mode, deriv);
  }
};

}  // namespace hydroservo
