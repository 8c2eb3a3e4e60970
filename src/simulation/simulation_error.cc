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

SimulationError::SimulationError(const std::string& what, double t_s, const Plant& plant,
                                 const StateVector& x, const std::string& likely_cause)
    : std::runtime_error(what),
      message_(Compose(what, t_s, plant, x, likely_cause)),
      time_s_(t_s) {}

}  // namespace hydroservo
