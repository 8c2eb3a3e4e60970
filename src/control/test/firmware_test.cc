// The fixed-point firmware (firmware/hs_pid.c) against an independent 64-bit reference of the same
// arithmetic, against the floating-point controller, and in the closed loop.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "control/firmware_gains.h"
#include "control/microcontroller_pd.h"
#include "control/sampled_law.h"
#include "simulation/metrics.h"
#include "simulation/simulator.h"

namespace hydroservo {
namespace {

// The firmware's arithmetic in 64 bits, written from its documented formats: floor division for
// the shifts, the velocity filter's remainder carried, saturation where the firmware stores.
struct Reference {
  bool started = false;
  int64_t y_prev = 0, v_q8 = 0, i_q18 = 0, rem_q20 = 0;
  static int64_t FloorDiv(int64_t x, int64_t d) { return x >= 0 ? x / d : -((-x + d - 1) / d); }
  static int64_t Clamp(int64_t x, int64_t lo, int64_t hi) { return std::min(std::max(x, lo), hi); }
  // Inputs in Qk of 11-bit counts (k = input_frac_bits): each product with them is divided by
  // 2^k, the velocity's step is dy 2^(8 - k).
  int16_t Step(const hs_pid_config& c, int64_t r, int64_t y) {
    const int k = c.input_frac_bits;
    const int64_t scale = int64_t{1} << k;
    r = Clamp(r, 0, 2048 * scale - 1);
    y = Clamp(y, 0, 2048 * scale - 1);
    const int64_t e = r - y, out_max_q8 = c.out_max * 256;
    if (started) {
      // Rounded to Q8, the remainder carried into the next step; none once saturated.
      const int64_t f = c.a_q12 * v_q8 + (4096 - c.a_q12) * (y - y_prev) * (256 / scale) + rem_q20;
      v_q8 = FloorDiv(f + 2048, 4096);
      rem_q20 = f - 4096 * v_q8;
      if (v_q8 != Clamp(v_q8, -65535, 65535)) v_q8 = Clamp(v_q8, -65535, 65535), rem_q20 = 0;
    }
    started = true;
    y_prev = y;
    int64_t u = Clamp(FloorDiv(c.kp_q8 * e, scale) - FloorDiv(c.kd_q4 * v_q8, 16), -4 * out_max_q8,
                      4 * out_max_q8);
    if (c.ki_q18 != 0) {
      const int64_t now = u + FloorDiv(i_q18, 1024), step = FloorDiv(c.ki_q18 * e, scale);
      if (!((now >= out_max_q8 && step > 0) || (now <= -out_max_q8 && step < 0)))
        i_q18 =
            Clamp(i_q18 + step, -c.out_max * (int64_t{1} << 18), c.out_max * (int64_t{1} << 18));
      u += FloorDiv(i_q18, 1024);
    }
    return static_cast<int16_t>(Clamp(FloorDiv(u + 128, 256), -c.out_max, c.out_max));
  }
};

const FirmwareScaling kPaper{0.2 / 1023, 10.0 / 1023, 1e-3, 1023};

TEST(Firmware, BitExactWithTheReferenceOverLongRandomSequences) {
  std::mt19937_64 rng(2024);
  for (const auto& gains :
       {ConvertGains(1000, 0, 7.4, 5e-3, kPaper), ConvertGains(3000, 1500, 2, 0, kPaper),
        ConvertGains(500, 500, 20, 0.05, kPaper)}) {
    hs_pid_state s;
    hs_pid_init(&s);
    Reference ref;
    std::uniform_int_distribution<int> any(0, 2200), jump(0, 9);  // past the inputs' 2047
    int r = 500, y = 500;
    for (int k = 0; k < 200000; ++k) {
      if (jump(rng) == 0) r = any(rng);
      y = jump(rng) < 2 ? any(rng) : std::clamp(y + jump(rng) - 4, 0, 1023);
      ASSERT_EQ(hs_pid_step(&gains.config, &s, static_cast<uint16_t>(r), static_cast<uint16_t>(y)),
                ref.Step(gains.config, r, y))
          << "step " << k;
      ASSERT_EQ(s.v_q8, ref.v_q8);
      ASSERT_EQ(s.v_rem_q20, ref.rem_q20);
      ASSERT_EQ(s.i_q18, ref.i_q18);
    }
  }
}

// Issue 25.1: the inputs of a 12- to 16-bit ADC, in Qk of 11-bit counts, against the reference on
// long random sequences over the whole range (a 12-bit ADC's counts above 2047 were clamped, and
// the loop stalled at full scale).
TEST(Firmware, BitExactWithTheReferenceForEveryAdcWidthUpToSixteenBits) {
  std::mt19937_64 rng(25001);
  for (int bits = 12; bits <= 16; ++bits) {
    const FirmwareScaling wide{0.2 / ((1 << bits) - 1), 10.0 / 1023, 1e-3, 1023, bits - 11};
    const FirmwareGains g = ConvertGains(1000, 500, 7.4, 5e-3, wide);
    ASSERT_EQ(g.config.input_frac_bits, bits - 11);
    // The gains are per 2^k counts: the paper's 20 counts per count at 10 bits, about 40 at 11.
    EXPECT_NEAR(g.config.kp_q8 / 256.0, 1000 * 0.2 / ((1 << bits) - 1) * (1 << (bits - 11)) * 102.3,
                1.0 / 256);
    hs_pid_state s;
    hs_pid_init(&s);
    Reference ref;
    const int top = (1 << bits) - 1;
    std::uniform_int_distribution<int> any(0, std::min(top + 100, 65535)), jump(0, 9),
        walk(-40, 40);
    int r = top / 2, y = top / 2;
    for (int k = 0; k < 100000; ++k) {
      if (jump(rng) == 0) r = any(rng);
      y = jump(rng) < 2 ? any(rng) : std::clamp(y + walk(rng), 0, top);
      ASSERT_EQ(hs_pid_step(&g.config, &s, static_cast<uint16_t>(r), static_cast<uint16_t>(y)),
                ref.Step(g.config, r, y))
          << bits << " bits, step " << k;
      ASSERT_EQ(s.v_q8, ref.v_q8);
      ASSERT_EQ(s.v_rem_q20, ref.rem_q20);
      ASSERT_EQ(s.i_q18, ref.i_q18);
    }
  }
}

// The velocity filter with no input decays to zero whatever its pole. Rounded to nearest with no
// remainder carried, a v / 4096 rounds back to v once |v| <= 2^11 / (4096 - a): at a = 3896
// (4 kHz, tau 5 ms) a one-count move left v_q8 at 10 for good, a constant D term that stalled a
// PD short of its target.
TEST(Firmware, TheVelocityFilterHasNoDeadBand) {
  for (int16_t a_q12 : {0, 2048, 3896, 4000, 4095}) {
    for (int dy : {1, -1, 40, -40}) {
      const hs_pid_config c{256, 0, 16, a_q12, 1023, 0};
      hs_pid_state s;
      hs_pid_init(&s);
      hs_pid_step(&c, &s, 1000, 1000);
      hs_pid_step(&c, &s, 1000, static_cast<uint16_t>(1000 + dy));
      if (a_q12 <= 4000) {
        EXPECT_NE(s.v_q8, 0) << "the move is seen: a_q12 " << a_q12;
      }
      // |v| falls by at least one every step: from at most 2^8 |dy| it is 0 within that many.
      for (int i = 0; i < 256 * 40; ++i)
        hs_pid_step(&c, &s, 1000, static_cast<uint16_t>(1000 + dy));
      EXPECT_EQ(s.v_q8, 0) << "a_q12 " << a_q12 << ", a step of " << dy << " counts";
    }
  }
}

// The widest input (16 bits, k = 5) at the extreme gains and states: every dy with every
// reference at the ends and the middle, and every reference with the extreme dy.
TEST(Firmware, NoOverflowForSixteenBitInputsAtTheExtremeGainsAndStates) {
  constexpr int top = 65535;
  for (const hs_pid_config c : {hs_pid_config{32767, 32767, 32767, 0, 2047, 5},
                                hs_pid_config{-32768, -32768, -32768, 4096, 2047, 5},
                                hs_pid_config{32767, -32768, 32767, 2048, 1023, 5}}) {
    const int64_t i_max = int64_t{c.out_max} << 18;
    const auto check = [&](int64_t v0, int dy, int r) {
      const int y_prev = dy >= 0 ? 0 : top, y = y_prev + dy;
      const int64_t i0 = (r % 2 == 0) ? i_max : -i_max;
      // The carried remainder at either extreme, each at the extreme steps too (r takes both
      // parities). The carried remainder at either extreme, at the extreme steps too (r takes both
      // parities).
      const int16_t rem0 = (dy + r) % 2 == 0 ? -2048 : 2047;
      hs_pid_state s{1, static_cast<uint16_t>(y_prev), static_cast<int32_t>(v0),
                     static_cast<int32_t>(i0), rem0};
      Reference ref{true, y_prev, v0, i0, rem0};
      ASSERT_EQ(hs_pid_step(&c, &s, static_cast<uint16_t>(r), static_cast<uint16_t>(y)),
                ref.Step(c, r, y))
          << dy << " " << r;
      ASSERT_EQ(s.v_q8, ref.v_q8);
      ASSERT_EQ(s.v_rem_q20, ref.rem_q20);
      ASSERT_EQ(s.i_q18, ref.i_q18);
    };
    for (int64_t v0 : {-65535, 0, 65535}) {
      for (int dy = -top; dy <= top; ++dy)
        for (int r : {0, 1, top / 2, top - 1, top}) check(v0, dy, r);
      for (int r = 0; r <= top; ++r)
        for (int dy : {-top, -1, 0, 1, top}) check(v0, dy, r);
      if (::testing::Test::HasFatalFailure()) return;
    }
  }
}

TEST(Firmware, NoOverflowForEveryErrorAndStepAtTheExtremeGainsAndStates) {
  // Every (e, dy) with |e|, |dy| <= 2047 from the extreme filter states, at the largest gains of
  // either sign; int32 overflow would differ from the 64-bit reference (and trip UBSan).
  for (const hs_pid_config c : {hs_pid_config{32767, 32767, 32767, 0, 2047, 0},
                                hs_pid_config{-32768, -32768, -32768, 4096, 2047, 0},
                                hs_pid_config{32767, -32768, 32767, 2048, 1023, 0}}) {
    // The integral at either end of its range (it never leaves it after a reset).
    const int64_t i_max = int64_t{c.out_max} << 18;
    for (int64_t v0 : {-65535, 0, 65535}) {
      for (int dy = -2047; dy <= 2047; ++dy) {
        const int y_prev = dy >= 0 ? 0 : 2047, y = y_prev + dy;
        for (int r = 0; r <= 2047; ++r) {
          const int64_t i0 = (r % 2 == 0) ? i_max : -i_max;
          // The carried remainder at either extreme, each at the extreme steps too (r takes both
          // parities).
          // The carried remainder at either extreme, at the extreme steps too (r takes both
          // parities).
          const int16_t rem0 = (dy + r) % 2 == 0 ? -2048 : 2047;
          hs_pid_state s{1, static_cast<uint16_t>(y_prev), static_cast<int32_t>(v0),
                         static_cast<int32_t>(i0), rem0};
          Reference ref{true, y_prev, v0, i0, rem0};
          ASSERT_EQ(hs_pid_step(&c, &s, static_cast<uint16_t>(r), static_cast<uint16_t>(y)),
                    ref.Step(c, r, y));
          ASSERT_EQ(s.v_q8, ref.v_q8);
          ASSERT_EQ(s.v_rem_q20, ref.rem_q20);
          ASSERT_EQ(s.i_q18, ref.i_q18);
        }
      }
    }
  }
}

TEST(Firmware, StaysWithinItsQuantizationOfTheFloatingPointController) {
  // The float PD on the same counts, without PWM rounding or delay. The difference is the output's
  // rounding (half a count) and the filtered velocity's: with its remainder carried it stays
  // within one Q8 count (1/256 count per sample) of the exact filter's, times Kd in counts. (In
  // Q20 the carried state 4096 v + r differs from the exact filter's by d, d' = (a d + (4096 - a)
  // r) / 4096 with |r| <= 2048, so |d| <= 2048 throughout, and 4096 v by |d - r| <= 4096.)
  MicrocontrollerPdOptions o;
  o.delay_samples = 0;
  o.dac_bits = 0;
  const FirmwareGains g =
      ConvertGains(o.kp_v_per_m, 0, o.kd_v_s_per_m, o.derivative_filter_time_constant_s, kPaper);
  const double kd_counts = g.config.kd_q4 / 16.0;
  const double bound_counts = 0.5 + kd_counts / 256.0 + 1e-3;
  DiscreteStateLayout layout;
  const SampledLaw fs(AsLaw(o), nullptr, 5e6, layout);
  DiscreteState fs_state = layout.initial();
  hs_pid_state s;
  hs_pid_init(&s);
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<int> step(-3, 3), jump(0, 200), any(0, 1023);
  int r = 600, y = 400;
  double worst = 0.0;
  for (int k = 0; k < 100000; ++k) {
    if (jump(rng) == 0) r = any(rng);
    y = std::clamp(y + step(rng), 0, 1023);
    const double counts =
        hs_pid_step(&g.config, &s, static_cast<int16_t>(r), static_cast<int16_t>(y));
    const double wanted_v = fs.Sample(fs_state, {r * kPaper.metres_per_count, 0.0, 0.0},
                                      y * kPaper.metres_per_count, 0.0);
    if (std::abs(wanted_v) < o.output_limit_v - 0.1)
      worst = std::max(worst, std::abs(counts - wanted_v / kPaper.volts_per_count));
  }
  std::printf("largest firmware - float difference: %.3f PWM counts (bound %.3f)\n", worst,
              bound_counts);
  EXPECT_LE(worst, bound_counts);
  EXPECT_GT(worst, 0.0);
}

TEST(Firmware, GainsReportTheirQuantizationAndRefuseWhatDoesNotFit) {
  const FirmwareGains g = ConvertGains(1000, 0, 7.4, 5e-3, kPaper);
  EXPECT_EQ(g.config.kp_q8, 20 * 256);  // 1000 V/m x (0.2/1023 m) / (10/1023 V) = 20 exactly
  EXPECT_EQ(g.config.kd_q4, 148 * 16);
  EXPECT_EQ(g.config.a_q12, static_cast<int16_t>(std::lround(std::exp(-0.2) * 4096)));
  for (const GainQuantization& q : g.report) EXPECT_LE(std::abs(q.relative_error), 1e-3) << q.key;
  // Issue 11: the limit was "kp_q8 = 20000 (firmware units) ... at most 127.996"; it is the
  // scenario's: int16 Q8 holds 32767 / 256 counts per count, over 0.02 counts per count per V/m
  // of the paper's 10-bit ADC and PWM (0.2/1023 m, 10/1023 V) = 6399.8046875 V/m.
  try {
    ConvertGains(1e6, 0, 0, 0, kPaper);
    FAIL();
  } catch (const FirmwareGainError& e) {
    EXPECT_EQ(e.key(), "kp_v_per_m");
    EXPECT_THAT(e.what(), ::testing::HasSubstr("kp_v_per_m = 1e+06 V/m does not fit the "
                                               "firmware's kp_q8 (int16): at most 6399.8 V/m"));
  }
}

// Issue 11: the report against the Q formats worked by hand, in the scenario's units, on the
// paper's scaling (one count of error or velocity is 0.02 output counts per V/m).
TEST(Firmware, TheReportIsTheQFormatArithmeticInTheScenariosUnits) {
  const FirmwareGains g = ConvertGains(1234, 0.1, 0.001, 5e-4, kPaper);
  ASSERT_EQ(g.report.size(), 4u);
  // Kp: 1234 x 0.02 = 24.68 counts per count, x 2^8 = 6318.08 -> 6318 = 24.6796875 -> 1233.984375.
  const GainQuantization& kp = g.report[0];
  EXPECT_EQ(kp.key, "kp_v_per_m");
  EXPECT_EQ(kp.field, "kp_q8");
  EXPECT_EQ(kp.stored, 6318);
  EXPECT_NEAR(kp.quantized, 1233.984375, 1e-9);
  EXPECT_NEAR(kp.relative_error, (1233.984375 - 1234) / 1234, 1e-12);
  EXPECT_FALSE(kp.lossy());
  // Ki: 0.1 x 0.02 x 1e-3 = 2e-6 per sample, x 2^18 = 0.524 -> 1 = 1 / (2^18 x 2e-5) = 0.190735
  // V/(m s): 91 % lost.
  const GainQuantization& ki = g.report[1];
  EXPECT_EQ(ki.stored, 1);
  EXPECT_NEAR(ki.quantized, 1.0 / 262144 / 2e-5, 1e-12);
  EXPECT_TRUE(ki.lossy());
  // Kd: 0.001 x 0.02 / 1e-3 = 0.02, x 2^4 = 0.32 -> 0: the derivative is gone.
  const GainQuantization& kd = g.report[2];
  EXPECT_EQ(kd.stored, 0);
  EXPECT_EQ(kd.quantized, 0.0);
  EXPECT_EQ(kd.relative_error, -1.0);
  EXPECT_TRUE(kd.lossy());
  // tau = 0.5 ms: a = exp(-2) = 0.135335, x 2^12 = 554.33 -> 554, standing for
  // tau = -1e-3 / ln(554 / 4096).
  const GainQuantization& tau = g.report[3];
  EXPECT_EQ(tau.stored, 554);
  EXPECT_NEAR(tau.quantized, -1e-3 / std::log(554.0 / 4096), 1e-15);
  EXPECT_FALSE(tau.lossy());  // 0.03 %
  // Zero asked is zero stored, without loss.
  EXPECT_FALSE(ConvertGains(1000, 0, 7.4, 0, kPaper).report[1].lossy());
}

TEST(Firmware, ClosedLoopMatchesTheFloatingPointMicrocontrollerWithinAnAdcCount) {
  Scenario fl = DefaultScenario();
  Scenario fw = fl;
  std::get<MicrocontrollerPdOptions>(fw.controller).firmware = true;
  const SignalLog a = Simulate(fl).signals, b = Simulate(fw).signals;
  double worst = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i)
    worst = std::max(worst, std::abs(a.Column("position_m")[i] - b.Column("position_m")[i]));
  const double count = 0.2 / 1023;
  EXPECT_LT(worst, count);
  const RunMetrics ma = ComputeMetrics(a, fl.reference, true),
                   mb = ComputeMetrics(b, fw.reference, true);
  EXPECT_NEAR(*mb.rise_time_s, *ma.rise_time_s, 0.01 * *ma.rise_time_s);
  EXPECT_NEAR(mb.final_position_m, ma.final_position_m, count);
}

TEST(Firmware, PidInTheLoopMatchesTheFloatingPointPid) {
  Scenario fl = DefaultScenario();
  std::get<PlantParameters>(fl.plant).spring_stiffness_n_per_m =
      1e4;  // a load the integral must hold
  fl.duration_s = 3.0;
  MicrocontrollerLawOptions o;
  o.law.velocity_feedforward_v_s_per_m = 0.0;
  fl.controller = o;
  Scenario fw = fl;
  o.firmware = true;
  fw.controller = o;
  const SignalLog a = Simulate(fl).signals, b = Simulate(fw).signals;
  double worst = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i)
    worst = std::max(worst, std::abs(a.Column("position_m")[i] - b.Column("position_m")[i]));
  EXPECT_LT(worst, 2 * 0.2 / 1023);  // two ADC counts
  EXPECT_NEAR(b.Column("position_m").back(), 0.039, 0.2 / 1023);
}

}  // namespace
}  // namespace hydroservo
