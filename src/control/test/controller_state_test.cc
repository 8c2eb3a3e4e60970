// The run owns a sampled controller's discrete state: a copy of it at a sample is a checkpoint
// from which the run resumes bit for bit, and Reset starts it over.

#include <algorithm>
#include <bit>
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

#include "control/firmware_controller.h"
#include "control/press_cycle_controller.h"
#include "control/sampled_law_controller.h"
#include "model/load_pressure_plant.h"
#include "model/two_chamber_plant.h"

namespace hydroservo {
namespace {

constexpr double kT = 1e-3;
constexpr long kSamples = 1200;

// What a run carries from one sample to the next: the toy plant's state and the controller's.
struct Loop {
  StateVector x;
  DiscreteState controller;
};

// Samples [from, to) of the loop closed on a toy plant: the piston's speed 0.011 m/s per volt, a
// workpiece spring of 5 MN/m past 40 mm pushing on the cap side (the rod side at 1 MPa). Returns
// the bits of each sample's command and position, as signals.csv logs them.
std::vector<std::uint64_t> RunLoop(const SampledController& c, const Plant& plant,
                                   double cap_area_m2, double rod_area_m2, Loop& loop, long from,
                                   long to) {
  std::vector<std::uint64_t> bits;
  for (long k = from; k < to; ++k) {
    const double t_s = static_cast<double>(k) * kT;
    const double force_n = std::max(0.0, 5e6 * (loop.x[0] - 0.04));
    loop.x[3] = 1e6;
    loop.x[2] = (force_n + rod_area_m2 * loop.x[3]) / cap_area_m2;
    const double u = c.Sample(k, {0.06, 0.0, 0.0}, {&plant, t_s, &loop.x, 0}, loop.controller);
    loop.x[1] = 0.011 * u;
    loop.x[0] += loop.x[1] * kT;
    bits.push_back(std::bit_cast<std::uint64_t>(u));
    bits.push_back(std::bit_cast<std::uint64_t>(loop.x[0]));
  }
  return bits;
}

// The uninterrupted run, against one checkpointed halfway and resumed from the copy after the
// original went on, and against a reset and rerun.
void ExpectCheckpointAndResetReproduce(const SampledController& c, const Plant& plant,
                                       double cap_area_m2 = 1.0, double rod_area_m2 = 0.0) {
  StateVector x0;
  x0.fill(0.0);
  const auto run = [&](Loop& loop, long from, long to) {
    return RunLoop(c, plant, cap_area_m2, rod_area_m2, loop, from, to);
  };
  Loop whole{x0, c.InitialState()};
  const std::vector<std::uint64_t> uninterrupted = run(whole, 0, kSamples);

  Loop interrupted{x0, c.InitialState()};
  std::vector<std::uint64_t> resumed = run(interrupted, 0, kSamples / 2);
  Loop checkpoint = interrupted;
  const std::vector<std::uint64_t> went_on = run(interrupted, kSamples / 2, kSamples);
  const std::vector<std::uint64_t> from_copy = run(checkpoint, kSamples / 2, kSamples);
  EXPECT_EQ(from_copy, went_on);
  resumed.insert(resumed.end(), from_copy.begin(), from_copy.end());
  EXPECT_EQ(resumed, uninterrupted);
  EXPECT_EQ(checkpoint.controller, whole.controller);
  // The state matters: the second half from the state at the end differs.
  Loop stale{checkpoint.x, interrupted.controller};
  EXPECT_NE(run(stale, kSamples / 2, kSamples), went_on);

  c.Reset(interrupted.controller);
  EXPECT_EQ(interrupted.controller, c.InitialState());
  interrupted.x = x0;
  EXPECT_EQ(run(interrupted, 0, kSamples), uninterrupted);
}

PotentiometerOptions NoisyPotentiometer() {
  PotentiometerOptions p;
  p.noise_std_v = 2e-3;
  p.seed = 11;
  return p;
}

TEST(ControllerState, SampledPidResumesFromACheckpointBitForBit) {
  const LoadPressurePlant plant(ParameterSet("paper-5.2"));
  MicrocontrollerLawOptions o;  // a PID with clamping, the filter, a 10-bit PWM
  o.delay_samples = 3;
  const SampledLawController c(o, NoisyPotentiometer(), plant.ranges().half_stroke_m,
                               plant.ranges().supply_pressure_pa, plant, nullptr);
  // pid_integral_v, the filter's two, the delay line's three.
  ASSERT_EQ(c.discrete_states().size(), 6u);
  EXPECT_EQ(c.discrete_states()[0].name, "pid_integral_v");
  EXPECT_EQ(c.discrete_states()[5].name, "delay_line_3_v");
  EXPECT_EQ(c.InitialState().noise.size(), 1u);
  ExpectCheckpointAndResetReproduce(c, plant);
}

TEST(ControllerState, FirmwareOnTheHostResumesFromACheckpointBitForBit) {
  const LoadPressurePlant plant(ParameterSet("paper-5.2"));
  MicrocontrollerLawOptions o;
  o.firmware = true;
  const FirmwareController c(o, NoisyPotentiometer(), plant.ranges().half_stroke_m, plant);
  // hs_pid_state's five fields and the delay line's one.
  ASSERT_EQ(c.discrete_states().size(), 6u);
  EXPECT_EQ(c.discrete_states()[3].name, "firmware_i_q18");
  ExpectCheckpointAndResetReproduce(c, plant);
}

TEST(ControllerState, PressCycleResumesFromACheckpointBitForBit) {
  TwoChamberParameters p;
  const TwoChamberPlant plant(p);
  PressCycleOptions o;
  o.press_position_m = 0.05;
  o.dwell_s = 0.2;
  PressureTransducerOptions transducers;
  transducers.noise_std_pa = 2e4;
  const PressCycleController c(o, NoisyPotentiometer(), transducers, plant.ranges(),
                               {p.cap_area_m2, p.rod_side_area_m2}, plant);
  ExpectCheckpointAndResetReproduce(c, plant, p.cap_area_m2, p.rod_side_area_m2);
  // The run went through the cycle: it ends returning.
  StateVector x;
  x.fill(0.0);
  Loop loop{x, c.InitialState()};
  RunLoop(c, plant, p.cap_area_m2, p.rod_side_area_m2, loop, 0, kSamples);
  EXPECT_EQ(c.mode(loop.controller), PressMode::kReturn);
}

}  // namespace
}  // namespace hydroservo
