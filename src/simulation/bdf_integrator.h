#pragma once
// Integrates a stiff plant with SUNDIALS CVODE's variable-order BDF (Newton iteration, dense
// linear solver, the plant's automatic-differentiation Jacobian), behind the same calls the
// simulator makes of PlantIntegrator (dopri5). The witnesses are CVODE root functions; a reset
// map, and a held command that changes at a sample, restart CVODE there (CVodeReInit), since the
// right-hand side jumps.

#include <memory>

#include "model/plant.h"
#include "simulation/command_law.h"
#include "simulation/plant_integrator.h"
#include "simulation/solver_options.h"

namespace hydroservo {

class BdfIntegrator {
 public:
  using OutputSink = PlantIntegrator::OutputSink;

  /// Integrates the first `state_count` entries of the state: the plant's states, then the
  /// controller's continuous ones. Otherwise as PlantIntegrator's constructor.
  /// @pre plant outlives the integrator (options are copied); options are valid;
  ///      plant.states().size() <= state_count <= kMaxStates.
  BdfIntegrator(const Plant& plant, const SolverOptions& options,
                const StateVector& absolute_tolerance, const StateVector& x0,
                std::size_t state_count, double output_step_s, OutputSink sink);
  ~BdfIntegrator();
  BdfIntegrator(const BdfIntegrator&) = delete;
  BdfIntegrator& operator=(const BdfIntegrator&) = delete;

  /// As PlantIntegrator::AdvanceTo; `law_jumped` restarts CVODE at time().
  /// @throws SimulationError when the state diverges, CVODE fails or max_steps is hit.
  void AdvanceTo(double t_end, const CommandLaw& law, bool law_jumped);
  /// As PlantIntegrator::RunSampled: CVODE steps across samples, which read its interpolant;
  /// a sample that changes the command restarts it there.
  /// @throws SimulationError as AdvanceTo does.
  void RunSampled(double t_end, SampledInput& input);
  void EmitPending(const CommandLaw& law);

  double time_s() const;
  const StateVector& state() const;
  PlantMode mode() const;
  const SolverCounters& counters() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hydroservo
