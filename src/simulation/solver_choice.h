#pragma once
// `[solver] method = "auto"`: dopri5 unless the plant is stiff for it; then, under a sampled
// controller, dopri5 with the spool in closed form when the spool alone is stiff; else
// rosenbrock.

#include <string>

#include "model/plant.h"
#include "simulation/solver_options.h"

namespace hydroservo {

/// Why a run uses the method it uses.
struct SolverChoice {
  SolverMethod requested = SolverMethod::kAuto;
  SolverMethod method = SolverMethod::kDopri5;  ///< what runs: never kAuto
  /// The largest |eigenvalue| (1/s) of the plant's Jacobian over the probe states (below).
  double spectral_radius_per_s = 0.0;
  /// The step the accuracy allows at most, as far as known before the run: the controller's
  /// sample period (each sample that changes the command ends a step), else the output step.
  double step_scale_s = 0.0;
  /// spectral_radius_per_s * step_scale_s: above kStiffnessLimit dopri5, whose stability bounds
  /// its step to about 3.3 / rho, would take tens of steps where accuracy needs one.
  double stiffness_index = 0.0;
  /// The same over the Jacobian without the spool's rows and columns: the stiffness dopri5 sees
  /// when the spool is advanced in closed form (0 for a plant without a spool).
  double stiffness_index_without_spool = 0.0;
  /// The fastest mode that lies outside BDF5's stability sector (damping ratio below
  /// kBdf5SectorDamping), and its damping ratio: 0 when there is none. CVODE's BDF may then miss
  /// the tolerance (Explain says so). Probed at rest and with the piston moving, when bdf was
  /// asked for; 0 for the other methods.
  double lightly_damped_mode_rad_s = 0.0;
  double lightly_damped_mode_damping = 1.0;
  /// The run advances the spool in closed form (SolverOptions::spool_in_closed_form).
  bool spool_in_closed_form = false;
  /// What "auto" runs, or would run, on these indices.
  SolverMethod auto_method = SolverMethod::kDopri5;
  bool auto_spool_in_closed_form = false;
};

/// The stiffness index above which "auto" chooses a stiff method. The default scenario has 0.62
/// and each stiff corner of the issue (mass 1e-6 kg: 2.5e5; bulk modulus 1e13 Pa: 1.7e4) far
/// more. Measured with `hydroservo bench` (README, "Solvers"): along a mass sweep rosenbrock's
/// cost falls below dopri5's at index 8 (5.6 and 5.9 times the default), along a bulk-modulus
/// sweep near 12; dopri5's cost grows with the index (18 times the default at 49), rosenbrock's
/// stays near 5.
inline constexpr double kStiffnessLimit = 8.0;
/// For a stiff spool, the stiffness index without it up to which "auto" runs dopri5 with the
/// spool in closed form rather than rosenbrock, which a fast spool holds to its transient at every
/// command change: a valve at 102,760 rad/s with mass 0.0145 kg (15.6 without the spool) costs 34
/// times the default so and about 220 times under rosenbrock.
inline constexpr double kClosedFormSpoolStiffnessLimit = 30.0;
/// BDF of orders 3, 4 and 5 is A(alpha)-stable with alpha = 86.03, 73.35 and 51.84 degrees
/// (Hairer & Wanner II, V.2): a mode of damping ratio below cos(alpha) lies outside that
/// order's sector, where CVODE's order and error control leave errors past the tolerance (a
/// 1e-3 kg piston in open loop: its velocity 9.3e-5 m/s off, 900 times its absolute tolerance,
/// where rosenbrock is 6e-6 off). cos(alpha) by order, from 3.
inline constexpr double kBdfSectorDamping[] = {0.0692, 0.2865, 0.6179};
inline constexpr double kBdf5SectorDamping = kBdfSectorDamping[2];
/// |h lambda| within which classical rk4 is stable: 2.785 on the negative real axis, 2.83 on
/// the imaginary one; the smaller, rounded down.
inline constexpr double kRk4StabilityBound = 2.78;

/// Estimates the plant's stiffness at the start, on the free-mode Jacobian (automatic
/// differentiation) at the initial state and with the spool moved to either stop (a fully open
/// valve has the largest flow-pressure gain), and resolves `requested`: kAuto becomes kDopri5
/// when the stiffness index is at most kStiffnessLimit; past it, under a held (sampled) command,
/// kDopri5 with the spool in closed form when the spool itself is stiff and the index without it
/// is within kClosedFormSpoolStiffnessLimit (a servo valve far faster than the hydraulics); else
/// kRosenbrock. Any other method stays as asked.
SolverChoice ChooseSolver(SolverMethod requested, const Plant& plant, const StateVector& x0,
                          double step_scale_s, bool command_held);

/// One line for the summaries: what was asked, what ran, and the stiffness behind auto's choice.
std::string Explain(const SolverChoice& c);

}  // namespace hydroservo
