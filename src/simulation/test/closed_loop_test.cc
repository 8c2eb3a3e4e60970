// The paper's closed loop: the default scenario, and the sampled PD's limit.

#include <cmath>

#include <gtest/gtest.h>

#include "model/derived.h"
#include "simulation/metrics.h"
#include "simulation/simulator.h"

namespace hydroservo {
namespace {

TEST(ClosedLoop, DefaultScenarioSettlesAt39mmAtTheValvesSpeed) {
  const Scenario s = DefaultScenario();
  const SimulationResult r = Simulate(s);
  const RunMetrics m = ComputeMetrics(r.signals, s.reference, true);
  EXPECT_NEAR(m.final_position_m, 0.039, 0.5e-3);
  // The step saturates the valve: the piston cruises at the no-load speed Q_max / A.
  const double no_load = Derive(std::get<PlantParameters>(s.plant)).no_load_speed_m_s;
  EXPECT_NEAR(m.peak_speed_m_s / no_load, 1.0, 0.02);
  EXPECT_LT(m.max_abs_load_pressure_pa, std::get<PlantParameters>(s.plant).supply_pressure_pa);
  // 10-90 % of 39 mm at about the no-load speed takes at least 0.8 * 39 mm / 0.1096 m/s = 0.285 s.
  ASSERT_TRUE(m.rise_time_s.has_value());
  EXPECT_GT(*m.rise_time_s, 0.8 * 0.039 / no_load);
  EXPECT_LT(*m.rise_time_s, 0.35);
  EXPECT_LT(*m.overshoot_percent, 5.0);
  // One ADC count of 0.2 m / 1023 bounds the steady-state error.
  EXPECT_LT(std::abs(*m.steady_state_error_m), 0.2 / 1023);
  EXPECT_EQ(r.counters.controller_samples, 1000);
}

TEST(ClosedLoop, AnOverlyHighGainEndsInALimitCycleReportedAsSuch) {
  // Kp = 1e9 V/m saturates the command on one ADC count of error: with one sample of delay the
  // valve bangs between +-10 V and the piston swings about the target for good.
  Scenario s = DefaultScenario();
  std::get<MicrocontrollerPdOptions>(s.controller).kp_v_per_m = 1e9;
  const SignalLog log = Simulate(s).signals;
  const RunMetrics m = ComputeMetrics(log, s.reference, true);
  ASSERT_TRUE(m.oscillation.has_value());
  EXPECT_FALSE(m.settling_time_s.has_value());
  // Independent of the detector: the command still switches sign in the last 0.2 s.
  int switches = 0;
  for (std::size_t i = log.size() - 200; i < log.size(); ++i)
    if (log.Column("command_v")[i] * log.Column("command_v")[i - 1] < 0.0) ++switches;
  EXPECT_NEAR(m.oscillation->frequency_hz, switches / 2.0 / 0.2, 2.5);
  EXPECT_GT(m.oscillation->amplitude_m, 0.02 * 0.039);
  // The cycle is the same three seconds on: its mean and amplitude do not depend on the run.
  s.duration_s = 3.0;
  const RunMetrics longer = ComputeMetrics(Simulate(s).signals, s.reference, true);
  ASSERT_TRUE(longer.oscillation.has_value());
  EXPECT_NEAR(longer.oscillation->mean_m, m.oscillation->mean_m, 1e-6);
  EXPECT_NEAR(longer.oscillation->amplitude_m, m.oscillation->amplitude_m, 1e-6);
}

TEST(ClosedLoop, TheDefaultLoopCutShortIsUnsettled) {
  // At 0.5 s the piston still creeps at 8.5 mm/s toward 39 mm.
  Scenario s = DefaultScenario();
  s.duration_s = 0.5;
  EXPECT_TRUE(ComputeMetrics(Simulate(s).signals, s.reference, true).unsettled);
  s.duration_s = 1.0;
  EXPECT_FALSE(ComputeMetrics(Simulate(s).signals, s.reference, true).unsettled);
}

double MaxPositionGap(const SignalLog& a, const SignalLog& b) {
  double gap = 0.0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i)
    gap = std::max(gap, std::abs(a.Column("position_m")[i] - b.Column("position_m")[i]));
  return gap;
}

TEST(ClosedLoop, MicrocontrollerPdConvergesToTheContinuousPd) {
  // No delay, no quantization, no filter: the sampled loop differs from the continuous one by the
  // hold and the backward difference, both O(T).
  Scenario continuous = DefaultScenario();
  continuous.duration_s = 0.5;
  continuous.controller = ContinuousPdOptions{};
  const SignalLog truth = Simulate(continuous).signals;
  double previous = 0.0;
  for (double period : {1e-3, 1e-4, 1e-5}) {
    Scenario s = continuous;
    MicrocontrollerPdOptions o;
    o.sample_period_s = period;
    o.delay_samples = 0;
    o.dac_bits = 0;
    o.derivative_filter_time_constant_s = 0.0;
    s.controller = o;
    s.sensor.adc_bits = 0;
    const double gap = MaxPositionGap(Simulate(s).signals, truth);
    if (previous > 0.0) {
      EXPECT_GT(previous / gap, 5.0) << "T = " << period;
    }
    previous = gap;
  }
  EXPECT_LT(previous, 2e-6);
}

TEST(ClosedLoop, DelayLineSlowsTheLoopByWholeSamples) {
  Scenario s = DefaultScenario();
  auto& o = std::get<MicrocontrollerPdOptions>(s.controller);
  o.delay_samples = 0;
  const SignalLog undelayed = Simulate(s).signals;
  o.delay_samples = 3;
  const SignalLog delayed = Simulate(s).signals;
  // The valve is driven 3 ms later: the first non-zero command appears 3 samples later.
  auto first_command = [](const SignalLog& log) {
    const auto t = log.Column("t_s"), u = log.Column("command_v");
    for (std::size_t i = 0; i < t.size(); ++i)
      if (u[i] != 0.0) return t[i];
    return -1.0;
  };
  EXPECT_NEAR(first_command(delayed) - first_command(undelayed), 3e-3, 1e-12);
}

}  // namespace
}  // namespace hydroservo
