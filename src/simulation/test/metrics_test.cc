#include "simulation/metrics.h"

#include <cmath>

#include <gtest/gtest.h>

namespace hydroservo {
namespace {

SignalLog Response(double (*y)(double), double duration_s, double dt) {
  SignalLog log({"t_s", "reference_m", "position_m", "velocity_m_s", "load_pressure_pa"});
  for (int i = 0; i * dt <= duration_s + 1e-12; ++i) {
    const double t = i * dt;
    const double row[] = {t, 1.0, y(t), 0, 0};
    log.Append(row);
  }
  return log;
}

// The unit step response of w^2 / (s^2 + 2 z w s + w^2), z < 1.
double SecondOrderStep(double z, double w, double t) {
  const double wd = w * std::sqrt(1 - z * z);
  return 1.0 -
         std::exp(-z * w * t) * (std::cos(wd * t) + z / std::sqrt(1 - z * z) * std::sin(wd * t));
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
  const auto y = [](double t) { return SecondOrderStep(0.5, 10.0, t); };
  const RunMetrics m = ComputeMetrics(Response(y, 5.0, 1e-4), Reference::Step({0, 1, 0}), true);
  EXPECT_NEAR(*m.overshoot_percent, 100 * std::exp(-M_PI * 0.5 / std::sqrt(0.75)), 1e-3);
}

TEST(StepMetrics, ALimitCycleHasNoSettlingTimeButItsAmplitudeAndFrequency) {
  // A first-order rise that ends in a sustained 14 Hz swing of +-0.05 about 1: wider than the
  // 2 % band, so it never settles; the final value is the swing's mean.
  const auto y = [](double t) {
    return 1.0 - std::exp(-t / 0.05) + 0.05 * std::sin(2 * M_PI * 14.0 * t);
  };
  const RunMetrics m = ComputeMetrics(Response(y, 2.0, 1e-3), Reference::Step({0, 1, 0}), true);
  ASSERT_TRUE(m.oscillation.has_value());
  EXPECT_NEAR(m.oscillation->amplitude_m, 0.05, 0.05 * 0.01);  // 1 ms samples of a 71 ms period
  EXPECT_NEAR(m.oscillation->frequency_hz, 14.0, 0.2);
  // Whole periods only: a part period would bias the mean by up to amplitude / periods = 2e-3.
  EXPECT_NEAR(m.oscillation->mean_m, 1.0, 1e-4);
  EXPECT_FALSE(m.settling_time_s.has_value());
  EXPECT_NEAR(*m.steady_state_error_m, 0.0, 1e-3);
}

TEST(StepMetrics, ADecayingRingIsNotALimitCycle) {
  // zeta = 0.05 at 20 rad/s still rings after 3 s, but decays: a settling time, no limit cycle.
  const auto y = [](double t) { return SecondOrderStep(0.05, 20.0, t); };
  const RunMetrics m = ComputeMetrics(Response(y, 8.0, 1e-3), Reference::Step({0, 1, 0}), true);
  EXPECT_FALSE(m.oscillation.has_value());
  ASSERT_TRUE(m.settling_time_s.has_value());
  // The envelope exp(-z w t) / sqrt(1 - z^2) meets 2 % at t = ln(50 / sqrt(1 - z^2)) / (z w).
  EXPECT_LT(*m.settling_time_s, std::log(50 / std::sqrt(1 - 0.05 * 0.05)) / (0.05 * 20.0));
  EXPECT_GT(*m.settling_time_s, 3.0);
}

TEST(StepMetrics, ARunThatEndsBeforeTheResponseSettlesHasNoStepMetrics) {
  // tau = 1 s seen for 1 s: 63 % of the way, so the last sample is no final value.
  const auto y = [](double t) { return 1.0 - std::exp(-t); };
  const RunMetrics m = ComputeMetrics(Response(y, 1.0, 1e-3), Reference::Step({0, 1, 0}), true);
  EXPECT_TRUE(m.unsettled);
  EXPECT_FALSE(m.rise_time_s.has_value());
  EXPECT_FALSE(m.settling_time_s.has_value());
  EXPECT_FALSE(m.overshoot_percent.has_value());
  EXPECT_FALSE(m.steady_state_error_m.has_value());
  // Seen for 10 tau it settles at tau ln 50 = 3.9 s, within 90 % of the run.
  EXPECT_FALSE(ComputeMetrics(Response(y, 10.0, 1e-3), Reference::Step({0, 1, 0}), true).unsettled);
}

TEST(StepMetrics, AResponseStillDriftingAtTheEndHasNoStepMetrics) {
  // tau = 0.6 s seen for 3 s (5 tau): in the band for the last 40 % of the run, but the means of
  // its last two tenths still differ by 5.6e-3 > 2 % / 4 of the step.
  const auto y = [](double t) { return 1.0 - std::exp(-t / 0.6); };
  EXPECT_TRUE(ComputeMetrics(Response(y, 3.0, 1e-3), Reference::Step({0, 1, 0}), true).unsettled);
}

TEST(StepMetrics, AStepOfZeroHeightHasNoStepMetrics) {
  const auto y = [](double t) { return 1e-4 * std::sin(40.0 * t); };
  const RunMetrics m = ComputeMetrics(Response(y, 1.0, 1e-3), Reference::Step({0, 0, 0}), true);
  EXPECT_FALSE(m.rise_time_s || m.overshoot_percent || m.settling_time_s || m.oscillation);
}

TEST(StepMetrics, AGridCoarserThanAMillisecondWithholdsTheMetrics) {
  const auto y = [](double t) { return 1.0 - std::exp(-t / 0.1); };
  const RunMetrics m = ComputeMetrics(Response(y, 3.0, 0.01), Reference::Step({0, 1, 0}), true);
  EXPECT_TRUE(m.coarse_grid);
  EXPECT_FALSE(m.rise_time_s.has_value());
  EXPECT_TRUE(std::isnan(m.peak_speed_m_s));
  EXPECT_FALSE(
      ComputeMetrics(Response(y, 3.0, 1e-3), Reference::Step({0, 1, 0}), true).coarse_grid);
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
