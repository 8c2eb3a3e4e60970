// The distortion warning against records whose linearity is known by construction: a linear
// filter's response to a multisine has nothing at the lines the input leaves out; a hard clip
// (a saturating valve) puts its odd harmonics there.

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "identification/frf_estimate.h"
#include "identification/model_checks.h"
#include "identification/record.h"

namespace hydroservo {
namespace {

using ::testing::HasSubstr;

// Eight periods of a 1 Hz multisine at lines {1, 2, 3, 4, 6, 8, 11} through y = g(u), where g is
// a first-order lag (linear) followed by a hard limit at +-limit (infinite: none).
IoRecord Multisine(double limit) {
  const double dt_s = 1e-3, pi = std::acos(-1.0), tau_s = 0.02;
  IoRecord r;
  r.name = std::isinf(limit) ? "linear.csv" : "clipped.csv";
  double lag = 0.0;
  for (int k = 0; k < 8000; ++k) {
    const double t = k * dt_s;
    double u = 0.0;
    for (int h : {1, 2, 3, 4, 6, 8, 11}) u += std::cos(2.0 * pi * h * t + pi * h * h / 7.0);
    lag += dt_s / tau_s * (u - lag);  // forward Euler of tau y' = u - y: linear all the same
    r.t_s.push_back(t);
    r.u.push_back(u);
    r.y.push_back(std::clamp(lag, -limit, limit));
  }
  return r;
}

constexpr double kNoLimit = std::numeric_limits<double>::infinity();

Linearity Analyzed(const IoRecord& r) {
  // The lag's start-up transient is in the first period: skipped, as a user skips it.
  return AnalyzeLinearity(r, ExcitedFrequencies(r, 1.0), 1.0);
}

TEST(NonlinearRecords, ALinearResponseIsNotWarnedOf) {
  const Linearity lin = Analyzed(Multisine(kNoLimit));
  ASSERT_TRUE(lin.defined) << lin.why_undefined;
  EXPECT_LT(lin.distortion_percent, 0.1);
  EXPECT_TRUE(NonlinearRecords({lin}, {"linear.csv"}).empty());
}

TEST(NonlinearRecords, AClippedResponseIsWarnedOfByName) {
  const Linearity lin = Analyzed(Multisine(1.0));
  ASSERT_TRUE(lin.defined) << lin.why_undefined;
  EXPECT_GT(lin.distortion_percent, kMostDistortionPercent);
  const auto warnings = NonlinearRecords({Analyzed(Multisine(kNoLimit)), lin}, {"a.csv", "b.csv"});
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_THAT(warnings[0], HasSubstr("b.csv is visibly nonlinear"));
}

TEST(NonlinearRecords, ARecordWithoutPeriodsIsNotJudged) {
  Linearity undefined;
  undefined.distortion_percent = 50.0;  // what a broadband record's analysis never sets
  EXPECT_TRUE(NonlinearRecords({undefined}, {"chirp.csv"}).empty());
}

}  // namespace
}  // namespace hydroservo
