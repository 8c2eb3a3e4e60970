#include "simulation/stepper.h"

#include <fmt/format.h>

#include "simulation/simulation_error.h"

namespace hydroservo {

void CheckStepSize(double dt_s, double min_step_s, const PlantSystem& f, const StepWindow& w) {
  if (dt_s >= min_step_s) return;
  throw SimulationError(
      TerminationStatus::kStepCollapse,
      fmt::format("the step size collapsed to {:.3g} s (min_step_s = {:g})", dt_s, min_step_s),
      w.t0, *f.plant, w.x0,
      "a discontinuity the model does not smooth, tolerances tighter than double precision "
      "allows, a stiff end-stop contact, or a [solver] min_step_s above the steps the run needs");
}

}  // namespace hydroservo
