// The ATmega328P in simavr against the firmware compiled for the host: the same step, sample by
// sample, on inputs that sweep the ADC's range; its timing against the datasheet.

#include "mcu/avr_target.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace hydroservo {
namespace {

using ::testing::HasSubstr;

// 1 kHz at 16 MHz: 16000 cycles.
constexpr double kPeriodS = 1e-3;
// An ADC conversion: 13 ADC clocks at f_cpu / 128 (datasheet, table 24-1).
constexpr std::int64_t kConversionCycles = 13 * 128;

hs_pid_config Pid(std::int16_t ki_q18, std::int16_t out_max) {
  // Kp 2 counts per count, Kd 7.4 V s/m on the paper's scaling, the 5 ms filter at 1 kHz.
  return hs_pid_config{512, ki_q18, 2404, 3344, out_max, 0};
}

// References and readings that cross each other, saturate the output both ways and span
// 0..1023, from a fixed linear congruential generator.
struct Inputs {
  std::uint32_t state = 12345;
  std::int16_t Next() {
    state = state * 1664525u + 1013904223u;
    return static_cast<std::int16_t>((state >> 8) % 1024u);
  }
};

void ExpectSameAsHost(const hs_pid_config& config, int samples) {
  AvrTarget avr(DefaultAvrFirmwarePath(), config, kPeriodS);
  ASSERT_EQ(avr.clock_hz(), 16000000u);
  ASSERT_EQ(avr.period_cycles(), 16000);
  hs_pid_state host;
  hs_pid_init(&host);
  Inputs in;
  std::int16_t y = 512;
  for (int k = 0; k < samples; ++k) {
    const std::int16_t r = in.Next();
    // The reading moves by small steps most of the time and jumps now and then.
    y = k % 50 == 0 ? in.Next() : static_cast<std::int16_t>(std::clamp(y + (r - y) / 8, 0, 1023));
    const AvrSample s = avr.Sample(y, r);
    ASSERT_EQ(s.command_counts, hs_pid_step(&config, &host, r, y)) << "sample " << k;
    EXPECT_GT(s.busy_cycles, 100) << "sample " << k;
    EXPECT_LT(s.busy_cycles, avr.period_cycles()) << "sample " << k;
    // The outputs come after the conversion the timer's interrupt starts.
    EXPECT_GT(s.latency_cycles, kConversionCycles) << "sample " << k;
    EXPECT_LT(s.latency_cycles, kConversionCycles + s.busy_cycles + 64) << "sample " << k;
  }
}

TEST(AvrTargetTest, PdGivesTheHostBuildsCommands) { ExpectSameAsHost(Pid(0, 1023), 3000); }

TEST(AvrTargetTest, PidWithAnEightBitPwmGivesTheHostBuildsCommands) {
  ExpectSameAsHost(Pid(300, 255), 3000);
}

TEST(AvrSampleTimerTest, MakesExactPeriodsOnly) {
  const auto khz = AvrSampleTimerFor(16000);  // 1 kHz at 16 MHz
  ASSERT_TRUE(khz);
  EXPECT_EQ(khz->prescaler * (khz->compare + 1), 16000);
  EXPECT_EQ(khz->prescaler, 64);
  const auto ten_khz = AvrSampleTimerFor(1600);
  ASSERT_TRUE(ten_khz);
  EXPECT_EQ(ten_khz->prescaler, 8);
  EXPECT_EQ(ten_khz->compare, 199);
  EXPECT_EQ(AvrSampleTimerFor(262144)->compare, 255);  // 1024 x 256: the longest
  EXPECT_FALSE(AvrSampleTimerFor(262145));
  EXPECT_FALSE(AvrSampleTimerFor(160000));  // 100 Hz: 1024 x 156.25
  EXPECT_FALSE(AvrSampleTimerFor(0));
}

TEST(AvrTargetTest, ASamplePeriodTheTimerCannotMakeIsRefused) {
  try {
    AvrTarget avr(DefaultAvrFirmwarePath(), Pid(0, 1023), 0.01);
    FAIL() << "a 100 Hz period was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("160000 cycles"));
    EXPECT_THAT(e.what(), HasSubstr("timer 2"));
  }
}

TEST(AvrTargetTest, AStepLongerThanThePeriodIsAnOverrun) {
  // 10 us is 160 cycles: less than the ADC's conversion alone.
  AvrTarget avr(DefaultAvrFirmwarePath(), Pid(0, 1023), 1e-5);
  try {
    avr.Sample(500, 600);
    FAIL() << "the overrun was not noticed";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("sample 0"));  // an overrun, or no end within 2 periods
  }
}

TEST(AvrTargetTest, AMissingOrForeignElfIsRefusedByName) {
  const std::string missing = "/nonexistent/hs_pid_atmega328p.elf";
  EXPECT_THROW(
      {
        try {
          AvrTarget avr(missing, Pid(0, 1023), kPeriodS);
        } catch (const std::invalid_argument& e) {
          EXPECT_THAT(e.what(), HasSubstr(missing));
          EXPECT_THAT(e.what(), HasSubstr("missing"));
          throw;
        }
      },
      std::invalid_argument);
  const std::filesystem::path text =
      std::filesystem::temp_directory_path() / "hydroservo_avr_target_test.txt";
  std::ofstream(text) << "not an ELF file at all\n";
  EXPECT_THROW(
      {
        try {
          ReadAvrFirmwareInfo(text.string());
        } catch (const std::invalid_argument& e) {
          EXPECT_THAT(e.what(), HasSubstr("no AVR ELF"));
          throw;
        }
      },
      std::invalid_argument);
  std::filesystem::remove(text);
}

TEST(AvrTargetTest, TheBuildsElfDeclaresItsMcuAndClock) {
  const AvrFirmwareInfo info = ReadAvrFirmwareInfo(DefaultAvrFirmwarePath());
  EXPECT_EQ(info.mcu, "atmega328p");
  EXPECT_EQ(info.clock_hz, 16000000u);
}

}  // namespace
}  // namespace hydroservo
