#pragma once
// How the plant is integrated between controller samples.

#include <string>
#include <string_view>

#include "simulation/named_values.h"

namespace hydroservo {

enum class SolverMethod {
  kDopri5,  ///< adaptive Dormand-Prince 5(4) (Boost.Odeint), per-state tolerances, dense output
  kRk4,     ///< classical Runge-Kutta 4 with a fixed step (Boost.Odeint)
  kBdf,     ///< SUNDIALS CVODE's variable-order BDF with Newton on the AD Jacobian (stiff plants)
  /// Shampine's 4th-order Rosenbrock method on the AD Jacobian (stiff plants:
  /// simulation/rosenbrock4.h)
  kRosenbrock,
  kAuto,  ///< dopri5 unless the plant is stiff for it (simulation/solver_choice.h)
};

/// "dopri5", "rk4", "bdf", "rosenbrock" or "auto".
std::string ToString(SolverMethod m);
/// The method as the tables name what ran: "dopri5+spool" with the spool in closed form.
std::string SolverName(SolverMethod m, bool spool_in_closed_form);

struct SolverOptions {
  SolverMethod method = SolverMethod::kAuto;
  double relative_tolerance = 1e-6;
  /// One absolute tolerance per state, as CVODE advises: each near that state's noise level.
  /// Each state's default is the plant's or controller's StateInfo; these replace it by name.
  NamedValues absolute_tolerance;
  /// Multiplies every absolute tolerance, defaults and named ones alike (a study of the solver's
  /// error, or a reference run at tolerances 1e4 times tighter).
  double absolute_tolerance_scale = 1.0;
  double fixed_step_s = 1e-5;    ///< the rk4 step (cut to land on samples and outputs)
  double initial_step_s = 1e-5;  ///< first trial step of dopri5
  double min_step_s = 1e-12;     ///< below this the run stops: step size collapse
  long max_steps = 50'000'000;   ///< above this the run stops: too much work
  /// dopri5 under a held (sampled) command only: the spool's states advanced in closed form
  /// (SpoolValve::Advance) rather than stepped. Set by "auto" when the spool is dopri5's only
  /// stiff mode (solver_choice.h); not a scenario key.
  bool spool_in_closed_form = false;

  /// @throws std::invalid_argument naming the field, its value and the rule.
  void Validate() const;
};

/// Each state's default absolute tolerance is 1e-6 of its scale (model/load_pressure_plant.cc,
/// two_chamber_plant.cc). A tolerance above a tenth of that scale, like a relative one above 0.1,
/// lets an accepted step be wrong by a tenth of the state: a run at 1e300 ends anywhere.
inline constexpr double kMaxAbsoluteToleranceOverDefault = 1e5;

/// Checks the absolute tolerance a state is integrated at (after absolute_tolerance_scale).
/// @throws std::invalid_argument naming atol_STATE, its value and the bound, when `tolerance`
///         exceeds kMaxAbsoluteToleranceOverDefault x `default_tolerance`.
void CheckAbsoluteTolerance(std::string_view state, std::string_view unit, double tolerance,
                            double default_tolerance);

/// Counters of one run, as CVodeGetNumSteps and friends report them.
struct SolverCounters {
  long steps = 0;            ///< accepted integration steps
  long rejected_steps = 0;   ///< steps the error control refused
  long rhs_evaluations = 0;  ///< calls of the plant's right-hand side
  long controller_samples = 0;
  long spool_stop_events = 0;  ///< spool captures by and releases from its stops
  /// The method that ran: never kAuto (auto resolves before the run).
  SolverMethod method = SolverMethod::kDopri5;
  /// bdf and rosenbrock: Jacobian evaluations; bdf only: restarts (CVodeReInit at events and
  /// command jumps).
  long jacobian_evaluations = 0;
  long restarts = 0;
  /// The integrator advanced the spool in closed form (SolverOptions::spool_in_closed_form).
  bool spool_in_closed_form = false;
};

}  // namespace hydroservo
