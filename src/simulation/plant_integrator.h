#pragma once
// The hybrid driver: integrates the plant between the instants where its input may jump, with
// exact witness events (a spool's stop), through one Stepper (stepper.h: dopri5, rk4,
// rosenbrock, CVODE's BDF). The sampled loop, witness location, reset maps, health checks,
// max_steps and the outputs are written here once. The order of a run's intervals lives in
// simulator.cc.

#include <functional>
#include <memory>
#include <optional>

#include "model/plant.h"
#include "simulation/command_law.h"
#include "simulation/solver_options.h"

namespace hydroservo {

/// A controller sampled every period_s() whose command is held in between (zero-order hold):
/// one virtual call per sample and per step, no std::function on that path.
class SampledInput {
 public:
  virtual ~SampledInput() = default;
  virtual double period_s() const = 0;
  /// Runs sample k at t_k = k period_s() on the plant state there, in `mode`; returns the command
  /// the valve gets from t_k on.
  virtual double Sample(long k, const StateVector& x, PlantMode mode) = 0;
  /// The command the next sample will apply, when it is known already (a delay line holds it).
  virtual std::optional<double> NextCommand() const = 0;
};

class PlantIntegrator {
 public:
  /// Called at each output time t = j * output_step_s with the state there and the law in force;
  /// an empty sink records nothing.
  using OutputSink =
      std::function<void(double t_s, const StateVector& x, PlantMode mode, const CommandLaw& law)>;

  /// Integrates the first `state_count` entries of the state: the plant's states and, after
  /// them, the controller's continuous states (their derivatives come from the CommandLaw), with
  /// one absolute tolerance per state in `absolute_tolerance`.
  /// @pre plant outlives the integrator (options are copied); options are valid;
  ///      plant.states().size() <= state_count <= kMaxStates.
  PlantIntegrator(const Plant& plant, const SolverOptions& options,
                  const StateVector& absolute_tolerance, const StateVector& x0,
                  std::size_t state_count, double output_step_s, OutputSink sink);
  ~PlantIntegrator();
  PlantIntegrator(const PlantIntegrator&) = delete;
  PlantIntegrator& operator=(const PlantIntegrator&) = delete;

  /// Integrates from time() to t_end under `law`, emitting the outputs that fall in
  /// [time(), t_end). `law_jumped` says the command may have changed at time() (a new sample, a
  /// reference breakpoint), so no derivative of the previous interval is reused.
  /// A held spool is released at time() when the new command pulls it off its stop.
  /// @throws SimulationError when the state diverges, the step collapses or max_steps is hit.
  void AdvanceTo(double t_end, const CommandLaw& law, bool law_jumped);

  /// Runs a sampled loop from time() = 0 to t_end. While the command stays unchanged the plant
  /// is smooth across sample instants, so a step may span several samples: the samples inside
  /// read the step's interpolant (dopri5's 4th-order dense output), and the first sample that
  /// changes the command cuts the step there. Samples whose command is known to change, and
  /// the sample after a change, end a step exactly. rk4, rosenbrock and bdf end a step at every
  /// sample.
  /// @throws SimulationError as AdvanceTo does.
  void RunSampled(double t_end, SampledInput& input);

  /// Emits the output at time() if one falls there (the last grid point of a run).
  void EmitPending(const CommandLaw& law);

  /// The power terms (model/power_terms.h) integrated over the run so far (J): Simpson's rule on
  /// every stretch of an accepted step the run moved along, its midpoint read from the step's
  /// interpolant. The integrand is smooth inside a stretch: a stretch ends at every event and
  /// every jump of the input.
  const PowerTerms& work_j() const;
  double time_s() const;
  const StateVector& state() const;
  PlantMode mode() const;
  const SolverCounters& counters() const;
  SolverCounters& counters();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hydroservo
