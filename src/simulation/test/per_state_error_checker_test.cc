// The error norm runs over the run's integrated states alone: whatever the entries past them
// hold (an error, a NaN, a zero tolerance), it is the norm of the first count entries.

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "model/plant.h"
#include "simulation/per_state_error_checker.h"

namespace hydroservo {
namespace {

TEST(PerStateErrorChecker, IsTheLargestScaledErrorOfTheIntegratedStatesOnly) {
  constexpr std::size_t kCount = 13;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  StateVector atol{}, x{}, err{};
  for (std::size_t i = 0; i < kMaxStates; ++i) {
    atol[i] = i < kCount ? 1e-6 * static_cast<double>(i + 1) : 0.0;
    x[i] = i < kCount ? 2.0 : nan;
    err[i] = i < kCount ? 1e-7 : 1e3;
  }
  err[11] = 3e-6;  // the worst of the integrated states
  const PerStateErrorChecker checker(atol, 1e-3, kCount);
  const double expected = 3e-6 / (12e-6 + 2e-3);
  EXPECT_DOUBLE_EQ(checker.Norm(x, err), expected);
  EXPECT_DOUBLE_EQ(checker.NormOver<kCount>(x, err), expected);
  // A count of 8 leaves entry 11 out: the largest is then entry 0's (the smallest tolerance).
  const PerStateErrorChecker first_eight(atol, 1e-3, 8);
  EXPECT_DOUBLE_EQ(first_eight.Norm(x, err), 1e-7 / (1e-6 + 2e-3));
}

}  // namespace
}  // namespace hydroservo
