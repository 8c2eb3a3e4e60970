#include "cli/coefficients.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace hydroservo::cli {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

std::string Message(const std::string& option, const std::string& text, Spacing spacing) {
  try {
    ParseGrid(option, text, spacing);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(ParseGrid, LinearGridHasBothEndsAndDecimalSteps) {
  // linspace(0.1, 0.3, 3): the middle is 0.2 as written, not 0.1 + 0.1 in binary.
  EXPECT_THAT(ParseGrid("--vary k", "0.1:0.3:3"), ElementsAre(0.1, 0.2, 0.3));
  EXPECT_THAT(ParseGrid("--freqs-hz", "1:6:11"),
              ElementsAre(1, 1.5, 2, 2.5, 3, 3.5, 4, 4.5, 5, 5.5, 6));
  EXPECT_THAT(ParseGrid("--vary k", "2:-2:3"), ElementsAre(2, 0, -2));
}

TEST(ParseGrid, LogarithmicGridIsLogspace) {
  const std::vector<double> w = ParseGrid("--bode", "1:1000:4", Spacing::kLogarithmic);
  EXPECT_THAT(w, ElementsAre(1, 10, 100, 1000));
  // Equal ratios throughout, against MATLAB's logspace(-1, 2, 31).
  const std::vector<double> v = ParseGrid("--bode", "0.1:100:31", Spacing::kLogarithmic);
  ASSERT_EQ(v.size(), 31u);
  for (std::size_t i = 0; i < v.size(); ++i)
    EXPECT_NEAR(v[i], std::pow(10.0, -1.0 + 0.1 * static_cast<double>(i)), 1e-13 * v[i]);
}

TEST(ParseGrid, ListsAndRefusals) {
  EXPECT_THAT(ParseGrid("--bode", "1,5,50", Spacing::kLogarithmic), ElementsAre(1, 5, 50));
  EXPECT_THAT(Message("--bode", "0:10:5", Spacing::kLogarithmic), HasSubstr("0 < LO < HI"));
  EXPECT_THAT(Message("--bode", "10:1:5", Spacing::kLogarithmic), HasSubstr("0 < LO < HI"));
  EXPECT_THAT(Message("--bode", "1,-5", Spacing::kLogarithmic), HasSubstr("must be > 0"));
  EXPECT_THAT(Message("--vary k", "1:2:1", Spacing::kLinear), HasSubstr("N from 2 to"));
  EXPECT_THAT(Message("--vary k", "1:2:2.5", Spacing::kLinear), HasSubstr("whole N"));
  EXPECT_THAT(Message("--vary k", "1:2", Spacing::kLinear), HasSubstr("LO:HI:N"));
}

TEST(ParseGrid, EndsNearTheLargestDoubleStayFinite) {
  for (double v : ParseGrid("--vary k", "-1.7e308:1.7e308:5")) EXPECT_TRUE(std::isfinite(v));
}

TEST(StartStepStopAsGrid, SameValuesAsTheOldForm) {
  EXPECT_EQ(StartStepStopAsGrid("1:0.5:6"), "1:6:11");
  EXPECT_EQ(StartStepStopAsGrid("1:1:6"), "1:6:6");
  EXPECT_EQ(StartStepStopAsGrid("2:1:2"), "2");
  EXPECT_EQ(StartStepStopAsGrid("1,6"), "1,6");
  for (const char* old : {"1:0.5:6", "0.1:0.1:1", "3:0.25:4.5"})
    EXPECT_EQ(ParseRange("--freqs", old), ParseGrid("--freqs-hz", StartStepStopAsGrid(old))) << old;
}

}  // namespace
}  // namespace hydroservo::cli
