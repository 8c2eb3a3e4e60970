#include "io/number_text.h"

#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

namespace hydroservo {
namespace {

TEST(NumberText, ReadsTheWholeTextAsAFiniteNumber) {
  double v = -1.0;
  ASSERT_TRUE(ParseFiniteNumber("1e-3", v));
  EXPECT_EQ(v, 1e-3);
  ASSERT_TRUE(ParseFiniteNumber(" 2.5", v));
  EXPECT_EQ(v, 2.5);
  ASSERT_TRUE(ParseFiniteNumber("-0", v));
  EXPECT_TRUE(std::signbit(v));
}

// A subnormal is finite: signals.csv holds them, and from_chars and stod refuse them.
TEST(NumberText, ReadsASubnormal) {
  double v = 0.0;
  ASSERT_TRUE(ParseFiniteNumber("5.58e-309", v));
  EXPECT_GT(v, 0.0);
  EXPECT_LT(v, std::numeric_limits<double>::min());
  EXPECT_EQ(std::fpclassify(v), FP_SUBNORMAL);
}

TEST(NumberText, RefusesWhatIsNotAFiniteNumberAndLeavesTheValue) {
  for (const std::string text : {"", "1.5 mm", "nan", "inf", "1e999", "-1e999", "x", "1,5"}) {
    double v = 7.0;
    EXPECT_FALSE(ParseFiniteNumber(text, v)) << text;
    EXPECT_EQ(v, 7.0) << text;
  }
}

}  // namespace
}  // namespace hydroservo
