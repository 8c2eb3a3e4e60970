// The press cycle closed around the two-chamber plant: examples/press_single_rod.toml, a 40 mm
// single-rod press against a 5e6 N/m workpiece, pressing 5 kN for 0.5 s and returning.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

#include <gtest/gtest.h>

#include "io/scenario_file.h"
#include "sensors/pressure_transducer.h"
#include "simulation/simulator.h"

namespace hydroservo {
namespace {

struct PressRun {
  Scenario scenario;
  SignalLog log;
};

PressRun RunExample() {
  PressRun r;
  r.scenario = LoadScenario(std::string(HYDROSERVO_EXAMPLES_DIR) + "/press_single_rod.toml");
  r.log = Simulate(r.scenario).signals;
  return r;
}

double Mean(std::span<const double> v, std::size_t from, std::size_t to) {
  double sum = 0.0;
  for (std::size_t i = from; i < to; ++i) sum += v[i];
  return sum / static_cast<double>(to - from);
}

TEST(PressCycleRun, PressesAtTheSetpointWithinTheTransducersAccuracyAndReturns) {
  const PressRun run = RunExample();
  const auto& plant = std::get<TwoChamberOptions>(run.scenario.plant).parameters;
  const auto& cycle = std::get<PressCycleOptions>(run.scenario.controller);
  const SignalLog& log = run.log;
  const auto t = log.Column("t_s"), x = log.Column("position_m");
  const auto p1 = log.Column("cap_pressure_pa"), p2 = log.Column("rod_pressure_pa");
  const auto piston = log.Column("piston_force_n"), external = log.Column("external_force_n");
  ASSERT_EQ(run.scenario.output_step_s, cycle.sample_period_s);  // one row per sample

  // The force as the controller sees it (noise-free transducers: the ADC alone), to find the
  // dwell by its stated rule: from the first sample within dwell_band_n of the setpoint.
  const PressureTransducer transducer(run.scenario.pressure_sensors, plant.supply_pressure_pa);
  std::mt19937_64 unused(1);
  const auto measured = [&](std::size_t i) {
    return plant.cap_area_m2 * transducer.Measure(p1[i], unused) -
           plant.rod_side_area_m2 * transducer.Measure(p2[i], unused);
  };
  std::optional<std::size_t> contact, dwell;
  for (std::size_t i = 0; i < log.size() && !dwell; ++i) {
    if (!contact && measured(i) >= cycle.contact_force_n) contact = i;
    if (contact && std::abs(measured(i) - cycle.press_force_n) <= cycle.dwell_band_n) dwell = i;
  }
  ASSERT_TRUE(dwell);
  const std::size_t samples =
      static_cast<std::size_t>(std::lround(cycle.dwell_s / cycle.sample_period_s));
  ASSERT_LT(*dwell + samples + 200, log.size());

  // Each transducer's reading lies within half an ADC step of its pressure, so the estimate
  // A1 P1 - A2 P2 within (A1 + A2) step / 2 of the piston force: 2.47 N for 12 bits over
  // 10 MPa. The force PI's integral drives the estimate's mean to the setpoint; at rest the
  // workpiece carries the piston force (friction, inertia and damping vanish with the speed).
  const double bound_n =
      (plant.cap_area_m2 + plant.rod_side_area_m2) * transducer.resolution_pa() / 2.0;
  const std::size_t from = *dwell + samples / 2, to = *dwell + samples;
  const double piston_mean = Mean(piston, from, to), external_mean = Mean(external, from, to);
  std::printf(
      "press cycle: contact at %.3f s, dwell from %.3f s; over the dwell's second half piston "
      "force %.3f N, workpiece force %.3f N (setpoint %.0f N, bound +-%.3f N); final position "
      "%.4f mm\n",
      t[*contact], t[*dwell], piston_mean, external_mean, cycle.press_force_n, bound_n,
      1e3 * x[log.size() - 1]);
  EXPECT_NEAR(bound_n, 2.469, 1e-3);
  EXPECT_NEAR(piston_mean, cycle.press_force_n, bound_n);
  EXPECT_NEAR(external_mean, cycle.press_force_n, bound_n);

  // The dwell lasts dwell_s: still pressing 10 ms before its end, off the workpiece 150 ms after.
  EXPECT_NEAR(external[to - 10], cycle.press_force_n, cycle.dwell_band_n);
  EXPECT_EQ(external[to + 150], 0.0);
  // Back at return_position_m: within two counts of the 12-bit potentiometer (0.049 mm each;
  // the held press command over Kp adds ~0.03 mm), and at rest.
  const double count_m =
      2.0 * plant.half_stroke_m / (std::ldexp(1.0, run.scenario.sensor.adc_bits) - 1.0);
  EXPECT_NEAR(x[log.size() - 1], cycle.return_position_m, 2.0 * count_m);
  EXPECT_LT(std::abs(log.Column("velocity_m_s")[log.size() - 1]), 1e-3);
}

// The return's bumpless transfer without a position integral: a command held high at the switch (a
// wide band starts the dwell early, no dwell) must not leave an offset of u / Kp behind.
TEST(PressCycleRun, ReturnEndsAtItsPositionWhateverTheCommandAtTheSwitch) {
  PressRun run = RunExample();
  auto& cycle = std::get<PressCycleOptions>(run.scenario.controller);
  cycle.dwell_band_n = 3000.0;
  cycle.dwell_s = 0.0;
  const SignalLog log = Simulate(run.scenario).signals;
  const auto x = log.Column("position_m");
  const double half_m = std::get<TwoChamberOptions>(run.scenario.plant).parameters.half_stroke_m;
  const double count_m = 2.0 * half_m / (std::ldexp(1.0, run.scenario.sensor.adc_bits) - 1.0);
  EXPECT_NEAR(x[log.size() - 1], cycle.return_position_m, 2.0 * count_m);
}

}  // namespace
}  // namespace hydroservo
