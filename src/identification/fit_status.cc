#include "identification/fit_status.h"

#include <unsupported/Eigen/NonLinearOptimization>

namespace hydroservo {

bool Converged(FitStatus s) {
  switch (s) {
    case FitStatus::kConvergedCost:
    case FitStatus::kConvergedStep:
    case FitStatus::kConvergedCostAndStep:
    case FitStatus::kConvergedGradient:
    case FitStatus::kConvergedToRounding:
      return true;
    case FitStatus::kEvaluationLimit:
    case FitStatus::kFailed:
      return false;
  }
  return false;
}

std::string ToString(FitStatus s) {
  switch (s) {
    case FitStatus::kConvergedCost:
      return "converged_cost";
    case FitStatus::kConvergedStep:
      return "converged_step";
    case FitStatus::kConvergedCostAndStep:
      return "converged_cost_and_step";
    case FitStatus::kConvergedGradient:
      return "converged_gradient";
    case FitStatus::kConvergedToRounding:
      return "converged_to_rounding";
    case FitStatus::kEvaluationLimit:
      return "evaluation_limit";
    case FitStatus::kFailed:
      return "failed";
  }
  return "failed";
}

std::string Describe(FitStatus s) {
  switch (s) {
    case FitStatus::kConvergedCost:
      return "converged: the cost's relative reduction fell below its tolerance";
    case FitStatus::kConvergedStep:
      return "converged: the relative step fell below its tolerance";
    case FitStatus::kConvergedCostAndStep:
      return "converged: the cost's relative reduction and the relative step fell below their "
             "tolerances";
    case FitStatus::kConvergedGradient:
      return "converged: the residuals are orthogonal to the Jacobian's columns";
    case FitStatus::kConvergedToRounding:
      return "converged to rounding: no better point is resolvable in double precision";
    case FitStatus::kEvaluationLimit:
      return "stopped at its evaluation limit before converging";
    case FitStatus::kFailed:
      return "failed: the solver refused its input or was stopped";
  }
  return "failed";
}

FitStatus FitStatusFromMinpack(int info) {
  namespace lm = Eigen::LevenbergMarquardtSpace;
  switch (info) {
    case lm::RelativeReductionTooSmall:
      return FitStatus::kConvergedCost;
    case lm::RelativeErrorTooSmall:
      return FitStatus::kConvergedStep;
    case lm::RelativeErrorAndReductionTooSmall:
      return FitStatus::kConvergedCostAndStep;
    case lm::CosinusTooSmall:
      return FitStatus::kConvergedGradient;
    case lm::FtolTooSmall:
    case lm::XtolTooSmall:
    case lm::GtolTooSmall:
      return FitStatus::kConvergedToRounding;
    case lm::TooManyFunctionEvaluation:
      return FitStatus::kEvaluationLimit;
    default:  // ImproperInputParameters, UserAsked, NotStarted, Running
      return FitStatus::kFailed;
  }
}

}  // namespace hydroservo
