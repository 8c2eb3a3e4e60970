#include "simulation/solver_options.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

namespace hydroservo {

std::string ToString(SolverMethod m) {
  switch (m) {
    case SolverMethod::kDopri5:
      return "dopri5";
    case SolverMethod::kRk4:
      return "rk4";
    case SolverMethod::kBdf:
      return "bdf";
    case SolverMethod::kRosenbrock:
      return "rosenbrock";
    case SolverMethod::kAuto:
      return "auto";
  }
  return "?";
}

std::string SolverName(SolverMethod m, bool spool_in_closed_form) {
  return ToString(m) + (spool_in_closed_form ? "+spool" : "");
}

void SolverOptions::Validate() const {
  auto positive = [](const char* key, double v) {
    if (!(v > 0.0) || !std::isfinite(v))
      throw std::invalid_argument(fmt::format("solver {} = {:g} must be > 0", key, v));
  };
  // Below 100 eps the error estimate is rounding noise (MATLAB's ode45 raises RelTol to 100 eps);
  // above 0.1 an accepted step may be wrong by a tenth of the state, and the events and dense
  // output built on it mean nothing.
  constexpr double kMinRelativeTolerance = 100.0 * std::numeric_limits<double>::epsilon();
  if (!(relative_tolerance >= kMinRelativeTolerance && relative_tolerance <= 0.1))
    throw std::invalid_argument(fmt::format(
        "solver relative_tolerance = {:g} must lie in [{:.3g}, 0.1] (100 machine epsilons to 10 %)",
        relative_tolerance, kMinRelativeTolerance));
  for (const auto& [name, value] : absolute_tolerance.entries)
    positive(("atol_" + name).c_str(), value);
  positive("absolute_tolerance_scale", absolute_tolerance_scale);
  positive("fixed_step_s", fixed_step_s);
  positive("initial_step_s", initial_step_s);
  positive("min_step_s", min_step_s);
  if (max_steps <= 0)
    throw std::invalid_argument(fmt::format("solver max_steps = {} must be > 0", max_steps));
}

void CheckAbsoluteTolerance(std::string_view state, std::string_view unit, double tolerance,
                            double default_tolerance) {
  const double bound = kMaxAbsoluteToleranceOverDefault * default_tolerance;
  if (tolerance <= bound) return;
  throw std::invalid_argument(fmt::format(
      "solver atol_{} = {:g} {} (after absolute_tolerance_scale) must be <= {:g} {}: a tenth of "
      "the state's scale, {:g} times its default {:g} {}",
      state, tolerance, unit, bound, unit, kMaxAbsoluteToleranceOverDefault, default_tolerance,
      unit));
}

}  // namespace hydroservo
