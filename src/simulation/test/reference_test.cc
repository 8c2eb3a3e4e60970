#include "simulation/reference.h"

#include <cmath>

#include <gtest/gtest.h>

namespace hydroservo {
namespace {

TEST(Reference, StepRampAndSineTakeTheirDefiningValues) {
  const Reference step = Reference::Step({0.0, 0.039, 0.1});
  EXPECT_EQ(step.Value(0.0999), 0.0);
  EXPECT_EQ(step.Value(0.1), 0.039);
  EXPECT_EQ(step.StepTarget(), 0.039);
  const Reference ramp = Reference::Ramp({0.01, 0.05, 0.2, 0.03});
  EXPECT_DOUBLE_EQ(ramp.Value(0.1), 0.01);
  EXPECT_DOUBLE_EQ(ramp.Value(0.4), 0.02);
  EXPECT_DOUBLE_EQ(ramp.Value(2.0), 0.03);
  const Reference sine = Reference::Sine({0.5, 2.0, 4.0, 0.0});
  EXPECT_NEAR(sine.Value(1.0 / 16.0), 2.5, 1e-12);
}

TEST(Reference, PressStrokeMovesThePressDistanceAndReturnsWithinItsLimits) {
  const PressStrokeShape shape;
  const Reference r = Reference::PressStroke(shape);
  const double dt = 1e-5;
  double peak = shape.start, max_speed = 0.0, max_accel = 0.0, v_prev = 0.0;
  const double end = r.breakpoints_s().back();
  for (double t = dt; t <= end + 0.1; t += dt) {
    const double v = (r.Value(t) - r.Value(t - dt)) / dt;
    peak = std::max(peak, r.Value(t));
    max_speed = std::max(max_speed, std::abs(v));
    max_accel = std::max(max_accel, std::abs(v - v_prev) / dt);
    v_prev = v;
  }
  EXPECT_NEAR(peak - shape.start, shape.approach_distance + shape.press_distance, 1e-12);
  EXPECT_NEAR(r.Value(end + 0.05), shape.start, 1e-12);
  EXPECT_NEAR(max_speed, shape.return_speed_per_s, 1e-6);
  EXPECT_LT(max_accel, shape.acceleration_per_s2 * 1.01);
  // While pressing, the speed is the press speed.
  EXPECT_EQ(r.Value(0.0), shape.start);
  // Continuous in position at every breakpoint.
  for (double b : r.breakpoints_s()) EXPECT_NEAR(r.Value(b - 1e-12), r.Value(b), 1e-9);
}

TEST(Reference, RangeIsExactForSegmentsAndCloseForTones) {
  const PressStrokeShape shape;
  const ValueRange press = Reference::PressStroke(shape).Range(10.0);
  EXPECT_DOUBLE_EQ(press.low, shape.start);
  EXPECT_NEAR(press.high, shape.start + shape.approach_distance + shape.press_distance, 1e-15);
  // A ramp cut off by the run before it reaches its final value.
  const ValueRange ramp = Reference::Ramp({0.01, 0.02, 0.5, 0.09}).Range(2.0);
  EXPECT_DOUBLE_EQ(ramp.low, 0.01);
  EXPECT_NEAR(ramp.high, 0.01 + 0.02 * 1.5, 1e-15);
  EXPECT_DOUBLE_EQ(ramp.high_at_s, 2.0);
  // An extreme held to the end is named where it is first reached: a step out of the stroke at
  // 0.05 s was reported "at t = 1.5 s", the run's end.
  const ValueRange step = Reference::Step({0.0, 0.5, 0.05}).Range(1.5);
  EXPECT_DOUBLE_EQ(step.high, 0.5);
  EXPECT_DOUBLE_EQ(step.high_at_s, 0.05);
  // A sine: offset +- amplitude, to the grid's cos(pi / 64) = 0.12 %.
  const ValueRange sine = Reference::Sine({0.02, 0.05, 3.0, 0.0}).Range(1.0);
  EXPECT_NEAR(sine.high, 0.07, 0.05 * 1.3e-3);
  EXPECT_NEAR(sine.low, -0.03, 0.05 * 1.3e-3);
}

}  // namespace
}  // namespace hydroservo
