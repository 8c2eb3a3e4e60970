#include "simulation/end_stop_contacts.h"

#include <array>
#include <cmath>

#include <gtest/gtest.h>

namespace hydroservo {
namespace {

// A piston bouncing off the outer stop at 0.1 m: x = 0.1 + 0.002 sin(2 pi t) on a 10 ms grid
// (beyond the stop for 0 < t < 0.5), then the inner stop from t = 1.5 s to the end.
TEST(EndStopContacts, EachStretchBeyondAStopWithItsSideSpeedAndDepth) {
  SignalLog log({"t_s", "position_m", "velocity_m_s"});
  const double pi = std::acos(-1.0);
  for (int k = 0; k <= 200; ++k) {
    const double t = 0.01 * k;
    const double x = t < 1.0 ? 0.1 + 0.002 * std::sin(2 * pi * t) : t < 1.495 ? 0.0 : -0.1005;
    const double v = t < 1.0 ? 0.004 * pi * std::cos(2 * pi * t) : t < 1.485 ? 0.0 : -0.3;
    log.Append(std::array<double, 3>{t, x, v});
  }
  const std::vector<EndStopContact> c = EndStopContacts(log, 0.1);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_NEAR(c[0].start_s, 0.01, 1e-12);
  EXPECT_NEAR(c[0].end_s, 0.49, 1e-12);
  EXPECT_EQ(c[0].side, 1);
  EXPECT_NEAR(c[0].impact_speed_m_s, 0.004 * pi, 1e-12);  // the speed at t = 0, coming in
  EXPECT_NEAR(c[0].max_penetration_m, 0.002, 1e-9);
  EXPECT_NEAR(c[1].start_s, 1.5, 1e-12);
  EXPECT_NEAR(c[1].end_s, 2.0, 1e-12);
  EXPECT_EQ(c[1].side, -1);
  EXPECT_NEAR(c[1].impact_speed_m_s, 0.3, 1e-12);
  EXPECT_NEAR(c[1].max_penetration_m, 0.0005, 1e-12);
  EXPECT_EQ(
      DescribeEndStopContacts(c).rfind("2 end-stop contact(s): at 0.0100 s on the outer stop", 0),
      0u)
      << DescribeEndStopContacts(c);
  // Within the stroke everywhere: none.
  SignalLog inside({"t_s", "position_m", "velocity_m_s"});
  inside.Append(std::array<double, 3>{0.0, 0.1, 1.0});
  EXPECT_TRUE(EndStopContacts(inside, 0.1).empty());
}

}  // namespace
}  // namespace hydroservo
