#pragma once
// Optimization-based tuning on the nonlinear model: the gains that minimize the time-weighted
// absolute error (ITAE) of the step and of the press stroke, subject to gain and phase margins of
// the linearized loop. NLopt's COBYLA (Debian's libnlopt-cxx-dev) does the search.

#include <string>

#include "linear/frequency_response.h"
#include "linear/transfer_function.h"
#include "simulation/simulator.h"

namespace hydroservo {

struct TuningOptions {
  std::string controller = "pid";  ///< "pd" or "pid"
  double min_gain_margin_db = 6.0;
  double min_phase_margin_deg = 45.0;
  int max_evaluations = 150;
  /// @throws std::invalid_argument naming the option and the rule.
  void Validate() const;
};

/// How far below its floor a margin may end and still count as met: COBYLA's constraint
/// tolerance, in dB and deg.
inline constexpr double kMarginToleranceDbOrDeg = 1e-3;

struct TuningResult {
  double kp_v_per_m, ki_v_per_m_s, kd_v_s_per_m;  ///< tuned (Ki = 0 for pd)
  double initial_kp, initial_ki, initial_kd;      ///< the starting design
  /// The PID's velocity feedforward 1 / K_v, kept from the design (0 for pd, which has none).
  double velocity_feedforward_v_s_per_m;
  /// The base with the tuned controller (pd_microcontroller or pid_microcontroller in the base's
  /// microcontroller): the run the step term of the objective measured.
  Scenario tuned;
  double objective, initial_objective;  ///< sum of the ITAEs, each over its start's
  /// The tuned linearized loop's smallest margins and where they are read; a margin is infinite
  /// (its frequency NaN) when the loop has no crossover of that kind.
  double gain_margin_db, phase_crossover_rad_s, phase_margin_deg, gain_crossover_rad_s;
  bool closed_loop_stable;
  /// Stable with both margins at or above their floors (to kMarginToleranceDbOrDeg). When false,
  /// the gains are the search's last point, not a design.
  bool feasible;
  std::string infeasibility;  ///< when not feasible: each failed constraint, value and floor
  int evaluations;
  std::string message;  ///< how the search ended
};

/// The objective runs the scenario's microcontroller (its sample period, delay and PWM) on the
/// scenario's own reference and the press stroke: pd as pd_microcontroller (Kp, Kd), pid as
/// pid_microcontroller (Kp, Ki, Kd and the designed velocity feedforward); the valve's saturation
/// and stops are in the model itself. The margins are those of C(s) G(s) e^{-s (d + 1/2) T} with G
/// the 5-state linearization at rest and the delay of d samples and the hold as a first-order Pade
/// approximation.
TuningResult Tune(const Scenario& base, const TuningOptions& o);

struct LoopCheck {
  TransferFunction loop{Polynomial({0.0}), Polynomial({1.0})};  ///< C G and the Pade delay
  Margins margins;
  bool closed_loop_stable = false;
};
/// That loop, its margins and the stability of its unity-feedback closed loop, for the gains.
LoopCheck CheckLoop(const Scenario& base, double kp, double ki, double kd);

}  // namespace hydroservo
