#include "simulation/simulation_error.h"

#include <iterator>

#include <fmt/format.h>

namespace hydroservo {
namespace {

std::string Compose(const std::string& what, double t_s, const Plant& plant, const StateVector& x,
                    const std::string& likely_cause) {
  std::string state;
  const auto states = plant.states();
  for (std::size_t i = 0; i < states.size(); ++i)
    fmt::format_to(std::back_inserter(state), "{}{} {:.6g}", i == 0 ? "" : ", ", states[i].name,
                   x[i]);
  return fmt::format("simulation stopped at t = {:.9g} s: {} (state: {}). Likely cause: {}", t_s,
                     what, state, likely_cause);
}

}  // namespace

std::string_view TerminationStatusName(TerminationStatus status) {
  switch (status) {
    case TerminationStatus::kCompleted:
      return "completed";
    case TerminationStatus::kNonFiniteState:
      return "non_finite_state";
    case TerminationStatus::kOutOfBounds:
      return "out_of_bounds";
    case TerminationStatus::kStepCollapse:
      return "step_collapse";
    case TerminationStatus::kTooMuchWork:
      return "too_much_work";
    case TerminationStatus::kSolverFailure:
      return "solver_failure";
    case TerminationStatus::kStoppedByUser:
      return "stopped_by_user";
  }
  return "unknown";
}

SimulationError::SimulationError(TerminationStatus status, const std::string& what, double t_s,
                                 const Plant& plant, const StateVector& x,
                                 const std::string& likely_cause)
    : std::runtime_error(what),
      status_(status),
      message_(Compose(what, t_s, plant, x, likely_cause)),
      time_s_(t_s),
      state_(x) {}

}  // namespace hydroservo
