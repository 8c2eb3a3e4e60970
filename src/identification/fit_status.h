#pragma once
// How a Levenberg-Marquardt fit ended: MINPACK's termination codes (Eigen's
// LevenbergMarquardtSpace::Status), as a result carries them instead of dropping them.

#include <string>

namespace hydroservo {

enum class FitStatus {
  kConvergedCost,         ///< the cost's relative reduction fell below ftol
  kConvergedStep,         ///< the relative step fell below xtol
  kConvergedCostAndStep,  ///< both at once
  kConvergedGradient,     ///< the residuals orthogonal to the Jacobian's columns (gtol)
  kConvergedToRounding,   ///< ftol, xtol or gtol below what doubles resolve: no better point
  kEvaluationLimit,       ///< stopped at the evaluation limit, not converged
  kFailed,                ///< improper input, or stopped by the residual function
};

/// The fits' default evaluation limit: this many residual evaluations per free parameter plus one
/// (MINPACK's maxfev = 400 (n + 1); the Jacobian's own evaluations are not counted).
inline constexpr int kEvaluationsPerParameter = 400;

/// True for the kConverged* statuses.
bool Converged(FitStatus s);

/// "converged_cost", "evaluation_limit", ...: the name JSON and Python give it.
std::string ToString(FitStatus s);

/// What it means, for a warning: "converged: the cost's relative reduction fell below ftol".
std::string Describe(FitStatus s);

/// Eigen's LevenbergMarquardtSpace::Status (its integer value) as a FitStatus.
FitStatus FitStatusFromMinpack(int info);

}  // namespace hydroservo
