// How the continuous output-error fit ended, carried to identify: an evaluation limit hit is a
// status and a warning, a converged fit neither.

#include <cmath>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "identification/identify.h"
#include "linear/time_response.h"
#include "simulation/excitation.h"

namespace hydroservo {
namespace {

const TransferFunction kEq11(Polynomial({9272.0}), Polynomial({1.0, 205.5, 10560.0, 0.0}));
const ModelStructure kEq11Structure{3, 0, true};

// 10 s at 1 kHz of the paper's plant driven by a 1-6 Hz multisine, noise of 1 % of its spread.
IoRecord NoisyMultisine() {
  std::vector<double> lines;
  for (double hz = 1.0; hz <= 6.0 + 1e-9; hz += 0.5) lines.push_back(hz);
  const Reference u_of_t = Reference::Multisine(SchroederMultisine(lines, 1.0));
  IoRecord r;
  r.name = "synthetic";
  for (int k = 0; k <= 10000; ++k) {
    r.t_s.push_back(k * 1e-3);
    r.u.push_back(u_of_t.Value(k * 1e-3));
  }
  r.y = ForcedResponse(kEq11, r.u, 1e-3).y;
  const double sigma = 1e-2 * std::sqrt(SquaredSpread(r.y) / static_cast<double>(r.y.size()));
  std::mt19937_64 rng(11);
  std::normal_distribution<double> noise(0.0, sigma);
  for (double& v : r.y) v += noise(rng);
  return r;
}

bool HasWarning(const IdentifyResult& r, const std::string& text) {
  for (const std::string& w : r.warnings)
    if (w.find(text) != std::string::npos) return true;
  return false;
}

TEST(FitOutputError, SaysWhetherItConvergedOrHitItsEvaluationLimit) {
  const IoRecord r = NoisyMultisine();
  // A start 30 % off in every coefficient: one evaluation per parameter cannot reach the minimum.
  const TransferFunction start(Polynomial({1.3 * 9272.0}),
                               Polynomial({1.0, 0.7 * 205.5, 1.3 * 10560.0, 0.0}));
  const OutputErrorResult converged = FitOutputError({r}, start, kEq11Structure);
  EXPECT_TRUE(Converged(converged.status)) << ToString(converged.status);
  const OutputErrorResult stopped = FitOutputError({r}, start, kEq11Structure, 1);
  EXPECT_EQ(stopped.status, FitStatus::kEvaluationLimit) << ToString(stopped.status);
  EXPECT_GT(stopped.cost, converged.cost);
  // The converged fit is the plant's, to the noise.
  const TransferFunction n = converged.model.Normalized();
  EXPECT_NEAR(n.den().coefficient(2), 205.5, 205.5 * 2e-2);
  EXPECT_NEAR(n.den().coefficient(1), 10560.0, 10560.0 * 2e-2);
  EXPECT_THROW(FitOutputError({r}, start, kEq11Structure, 0), std::invalid_argument);
}

TEST(Identify, WarnsWhenTheOutputErrorFitStopsAtItsEvaluationLimit) {
  const IoRecord r = NoisyMultisine();
  IdentifyOptions o;
  o.structure = kEq11Structure;
  const IdentifyResult converged = Identify({r}, o);
  EXPECT_TRUE(Converged(converged.output_error_status)) << ToString(converged.output_error_status);
  EXPECT_FALSE(HasWarning(converged, "evaluation limit"));
  o.evaluations_per_parameter = 1;
  const IdentifyResult stopped = Identify({r}, o);
  EXPECT_EQ(stopped.output_error_status, FitStatus::kEvaluationLimit)
      << ToString(stopped.output_error_status);
  EXPECT_TRUE(HasWarning(stopped, "the output-error fit stopped at its evaluation limit"));
  o.evaluations_per_parameter = 0;
  EXPECT_THROW(o.Validate(), std::invalid_argument);
}

TEST(FitStatus, MinpackCodesMapToTheirCriterion) {
  // Eigen's LevenbergMarquardtSpace::Status values, MINPACK's info.
  EXPECT_EQ(FitStatusFromMinpack(0), FitStatus::kFailed);
  EXPECT_EQ(FitStatusFromMinpack(1), FitStatus::kConvergedCost);
  EXPECT_EQ(FitStatusFromMinpack(2), FitStatus::kConvergedStep);
  EXPECT_EQ(FitStatusFromMinpack(3), FitStatus::kConvergedCostAndStep);
  EXPECT_EQ(FitStatusFromMinpack(4), FitStatus::kConvergedGradient);
  EXPECT_EQ(FitStatusFromMinpack(5), FitStatus::kEvaluationLimit);
  for (int info : {6, 7, 8}) EXPECT_EQ(FitStatusFromMinpack(info), FitStatus::kConvergedToRounding);
  EXPECT_EQ(FitStatusFromMinpack(9), FitStatus::kFailed);
  EXPECT_EQ(ToString(FitStatus::kEvaluationLimit), "evaluation_limit");
}

}  // namespace
}  // namespace hydroservo
