#pragma once
// Optimization-based tuning on the nonlinear model: the gains that minimize the time-weighted
// absolute error (ITAE) of the step and of the press stroke, subject to gain and phase margins of
// the linearized loop. NLopt's COBYLA (Debian's libnlopt-cxx-dev) does the search.

#include <string>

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

struct TuningResult {
  double kp_v_per_m, ki_v_per_m_s, kd_v_s_per_m;  ///< tuned
  double initial_kp, initial_ki, initial_kd;      ///< the starting design
  double objective, initial_objective;            ///< sum of the ITAEs, each over its start's
  double gain_margin_db, phase_margin_deg;        ///< of the tuned linearized loop
  int evaluations;
  std::string message;  ///< how the search ended
};

/// The objective runs the scenario's microcontroller (its sample period, delay and PWM) on the
/// 39 mm step and the press stroke; the valve's saturation and stops are in the model itself.
/// The margins are those of C(s) G(s) e^{-s (d + 1/2) T} with G the 5-state linearization at rest
/// and the delay of d samples and the hold as a first-order Pade approximation.
TuningResult Tune(const Scenario& base, const TuningOptions& o);

/// The margins of that loop for the gains.
void LoopMargins(const Scenario& base, double kp, double ki, double kd, double* gain_margin_db,
                 double* phase_margin_deg);

}  // namespace hydroservo
