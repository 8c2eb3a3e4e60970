#include "simulation/metrics.h"

#include <cmath>

#include <gtest/gtest.h>

namespace hydroservo {
namespace {

SignalLog Response(double (*y)(double), double duration_s, double dt) {
  SignalLog log;
  for (int i = 0; i * dt <= duration_s + 1e-12; ++i) {
    const double t = i * dt;
    log.push_back({t, 1.0, y(t), 0, 0, 0, 0, 0, 0});
  }
  return log;
}

TEST(StepMetrics, FirstOrderResponseHasTheAnalyticRiseAndSettlingTimes) {
  // y = 1 - exp(-t / tau): rise 10-90 % = tau ln 9, settling 2 % = tau ln 50.
  const auto y = [](double t) { return 1.0 - std::exp(-t / 0.1); };
  const RunMetrics m = ComputeMetrics(Response(y, 3.0, 1e-4), Reference::Step({0, 1, 0}), true);
  const double y_final = y(3.0);  // 1 - 1e-13
  EXPECT_NEAR(*m.rise_time_s, 0.1 * std::log(9.0), 1e-6);
  EXPECT_NEAR(*m.settling_time_s, 0.1 * std::log(50.0), 1e-6);
  EXPECT_NEAR(*m.overshoot_percent, 0.0, 1e-12);
  EXPECT_NEAR(*m.steady_state_error_m, 1.0 - y_final, 1e-15);
}

TEST(StepMetrics, UnderdampedResponseHasTheAnalyticOvershoot) {
  // Second order, zeta = 0.5, w = 10: overshoot exp(-pi z / sqrt(1 - z^2)) = 16.30 %.
  const auto y = [](double t) {
    const double z = 0.5, w = 10.0, wd = w * std::sqrt(1 - z * z);
    return 1.0 -
           std::exp(-z * w * t) * (std::cos(wd * t) + z / std::sqrt(1 - z * z) * std::sin(wd * t));
  };
  const RunMetrics m = ComputeMetrics(Response(y, 5.0, 1e-4), Reference::Step({0, 1, 0}), true);
  EXPECT_NEAR(*m.overshoot_percent, 100 * std::exp(-M_PI * 0.5 / std::sqrt(0.75)), 1e-3);
}

TEST(StepMetrics, OpenLoopHasNoStepOrTrackingMetrics) {
  const auto y = [](double t) { return t; };
  const RunMetrics m = ComputeMetrics(Response(y, 1.0, 1e-2), Reference::Step({0, 1, 0}), false);
  EXPECT_FALSE(m.rise_time_s.has_value());
  EXPECT_FALSE(m.rms_tracking_error_m.has_value());
  EXPECT_DOUBLE_EQ(m.final_position_m, 1.0);
}

}  // namespace
}  // namespace hydroservo
