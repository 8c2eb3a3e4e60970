#pragma once
// The one interface the hybrid driver (PlantIntegrator) steps every method through: try a step,
// read the state inside it, name what a failure likely means. The sampled loop, the witnesses,
// the resets, the health checks, max_steps and the outputs are the driver's alone.

#include <string_view>

#include "model/plant.h"
#include "simulation/plant_system.h"

namespace hydroservo {

/// The last accepted step, from (t0, x0) to (t1, x1). dxdt0 and dxdt1 are f at its ends when the
/// stepper has_end_derivatives().
struct StepWindow {
  double t0 = 0.0, t1 = 0.0;
  StateVector x0{}, dxdt0{}, x1{}, dxdt1{};
};

/// How the step about to be tried begins.
struct StepStart {
  /// On the trajectory the last step ended on (no reset map, no cut inside it, no new law).
  bool continues;
  /// The held command changed, or the spool left its stop, since the last step.
  bool command_jumped;
};

/// What a run stopped by a stepper's failure most likely needs, besides the plant's own causes.
struct FailureHints {
  std::string_view non_finite;     ///< the state is not finite
  std::string_view out_of_bounds;  ///< appended to the plant's hint for a state out of bounds
  std::string_view too_much_work;  ///< more than max_steps steps
};

class Stepper {
 public:
  virtual ~Stepper() = default;

  /// A step may run past sample instants while the command is steady (dopri5): the samples
  /// inside read the step's interpolant, and the first that changes the command cuts it there.
  virtual bool spans_samples() const { return false; }
  /// The step also ends at the next output instant (rk4, rosenbrock: their interpolant is not
  /// good enough there; bdf: CVODE sizes its first step from the distance to the limit).
  virtual bool lands_on_outputs() const = 0;
  /// The stepper takes dxdt0 = f(t0, x0) and gives dxdt1 = f(t1, x1) (first same as last).
  virtual bool has_end_derivatives() const = 0;

  /// One accepted step from (w.t0, w.x0) toward at most t_limit: sets w.t1, w.x1 (and w.dxdt1)
  /// and counts it in f.counters->steps.
  /// @throws SimulationError when the step size collapses or the method fails.
  virtual void TryStep(const PlantSystem& f, StepWindow& w, double t_limit, StepStart start) = 0;
  /// The state the run takes at s in [w.t0, w.t1).
  virtual StateVector StateAt(const PlantSystem& f, const StepWindow& w, double s) = 0;
  /// The trajectory at s in [w.t0, w.t1) on which witnesses are located: StateAt unless a cheaper
  /// interpolant is good enough for that.
  virtual StateVector TrajectoryAt(const PlantSystem& f, const StepWindow& w, double s) {
    return StateAt(f, w, s);
  }

  virtual FailureHints hints() const = 0;
};

/// An adaptive stepper's next trial step dt_s, after a refusal.
/// @throws SimulationError (kStepCollapse) at (w.t0, w.x0) when dt_s < min_step_s.
void CheckStepSize(double dt_s, double min_step_s, const PlantSystem& f, const StepWindow& w);

}  // namespace hydroservo
