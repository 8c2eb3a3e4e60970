#include "simulation/simulation_error.h"

#include <fmt/format.h>

namespace hydroservo {
namespace {

std::string Compose(const std::string& what, double t_s, const PlantState& x,
                    const std::string& likely_cause) {
  return fmt::format(
      "simulation stopped at t = {:.9g} s: {} (state: position {:.6g} m, velocity {:.6g} m/s, "
      "load pressure {:.6g} Pa, spool {:.6g} m, spool velocity {:.6g} m/s). Likely cause: {}",
      t_s, what, x[kPosition], x[kVelocity], x[kLoadPressure], x[kSpool], x[kSpoolVelocity],
      likely_cause);
}

}  // namespace

SimulationError::SimulationError(const std::string& what, double t_s, const PlantState& x,
                                 const std::string& likely_cause)
    : std::runtime_error(Compose(what, t_s, x, likely_cause)), time_s_(t_s) {}

}  // namespace hydroservo
