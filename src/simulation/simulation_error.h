#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

#include "model/plant.h"

namespace hydroservo {

/// Why a run ended, as Ceres' Summary and Drake's Simulator report it: sweeps, Python and the
/// studio tell a stop's kind without parsing its message.
enum class TerminationStatus {
  kCompleted,       ///< reached the scenario's duration
  kNonFiniteState,  ///< a state became NaN or infinite
  kOutOfBounds,     ///< a finite state the model cannot be in (Plant::CheckState)
  kStepCollapse,    ///< the adaptive step fell below min_step_s
  kTooMuchWork,     ///< more than max_steps steps
  kSolverFailure,   ///< the solver library refused to go on (a CVODE failure flag)
  kStoppedByUser,   ///< the caller's poll stopped the run (Ctrl-C in Python)
};

/// The status's name as metrics.json and Python spell it: "completed", "non_finite_state", ...
std::string_view TerminationStatusName(TerminationStatus status);

/// A run that cannot go on: the state diverged, the step size collapsed or the work limit was hit.
/// The message names the time, the state and the likely cause.
class SimulationError : public std::runtime_error {
 public:
  SimulationError(TerminationStatus status, const std::string& what, double t_s, const Plant& plant,
                  const StateVector& x, const std::string& likely_cause);
  TerminationStatus status() const { return status_; }
  const char* what() const noexcept override { return message_.c_str(); }
  double time_s() const { return time_s_; }
  /// The state at the stop, as the message shows it (possibly not finite).
  const StateVector& state() const { return state_; }
  /// Appends what the caller knows of the stop (the input jump at that instant).
  void AddNote(std::string_view note) {
    message_.append(message_.ends_with('.') ? " " : ". ").append(note);
  }

 private:
  TerminationStatus status_;
  std::string message_;
  double time_s_;
  StateVector state_;
};

}  // namespace hydroservo
