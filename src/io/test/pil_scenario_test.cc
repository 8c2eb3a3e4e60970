// Processor in the loop: the firmware's ELF on the emulated ATmega328P inside the closed loop
// gives the commands of the firmware compiled for the host (software in the loop), bit for bit,
// over whole runs; and the scenario keys that choose it refuse what cannot run.

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "io/test/scenario_error_of.h"

#include "io/run_metrics_json.h"
#include "io/scenario_file.h"
#include "io/signals_csv.h"
#include "mcu/avr_target.h"
#include "mcu/avr_targets.h"
#include "simulation/metrics.h"
#include "simulation/simulator.h"

namespace hydroservo {
namespace {

using ::testing::HasSubstr;

std::string ReadExample(const std::string& name) {
  std::ifstream in(std::string(HYDROSERVO_EXAMPLES_DIR) + "/" + name);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The scenario with the firmware on `target`, its [controller] otherwise as written.
Scenario OnTarget(std::string text, const std::string& target) {
  const std::string kind = "kind = \"pd_microcontroller\"";
  const std::size_t at = text.find(kind);
  if (at == std::string::npos) {
    text += "\n[controller]\n" + kind;
    return OnTarget(text, target);
  }
  text.insert(at + kind.size(), "\nfirmware = true\ntarget = \"" + target + "\"");
  return ParseScenario(text, "pil.toml");
}

// Both targets' signals.csv, byte for byte; the PIL run's cycle counts against its period.
void ExpectSameRun(const std::string& text) {
  const SimulationResult sil = Simulate(OnTarget(text, "host"));
  const SimulationResult pil = Simulate(OnTarget(text, "atmega328p"));
  ASSERT_GT(sil.signals.size(), 1000u);
  EXPECT_FALSE(sil.processor);
  EXPECT_TRUE(SignalsToCsv(pil.signals) == SignalsToCsv(sil.signals))
      << "the ATmega328P's run differs from the host build's";
  EXPECT_EQ(pil.counters.controller_samples, sil.counters.controller_samples);
  ASSERT_TRUE(pil.processor);
  const ProcessorLoad& p = *pil.processor;
  EXPECT_EQ(p.samples, pil.counters.controller_samples);
  EXPECT_EQ(p.period_cycles, 16000);  // 1 kHz at 16 MHz
  EXPECT_GT(p.min_cycles, 0);
  EXPECT_LE(p.min_cycles, p.max_cycles);
  EXPECT_LT(p.max_cycles, p.period_cycles);
  EXPECT_EQ(p.max_load(), static_cast<double>(p.max_cycles) / 16000.0);
  // The command moved over the run: the comparison saw the controller work.
  const auto command = pil.signals.Column("command_v");
  EXPECT_LT(*std::min_element(command.begin(), command.end()), -0.1);
  EXPECT_GT(*std::max_element(command.begin(), command.end()), 0.1);
}

TEST(ProcessorInTheLoop, DefaultScenarioGivesTheHostFirmwaresRunBitForBit) { ExpectSameRun(""); }

TEST(ProcessorInTheLoop, PressStrokeGivesTheHostFirmwaresRunBitForBit) {
  ExpectSameRun(ReadExample("press_stroke.toml"));
}

TEST(ProcessorInTheLoop, PidWithIntegralGivesTheHostFirmwaresRunBitForBit) {
  const std::string pid = R"([controller]
kind = "pid_microcontroller"
kp_v_per_m = 1000
ki_v_per_m_s = 2000
kd_v_s_per_m = 7.4
velocity_feedforward_v_s_per_m = 0
firmware = true
)";
  const SimulationResult sil = Simulate(ParseScenario(pid + "target = \"host\"\n", "a.toml"));
  const SimulationResult pil = Simulate(ParseScenario(pid + "target = \"atmega328p\"\n", "b.toml"));
  EXPECT_TRUE(SignalsToCsv(pil.signals) == SignalsToCsv(sil.signals));
  ASSERT_TRUE(pil.processor);
}

// Issue 26: the reader, Validate and the run each booted the ELF (four loads per simulate). Now
// the run loads and boots it once, on the caller's MCUs when given.
TEST(ProcessorInTheLoop, ARunLoadsAndBootsTheElfOnce) {
  const Scenario s = OnTarget("", "atmega328p");  // the reader checks the ELF, boots nothing
  AvrTargets targets;
  const SimulationResult r = Simulate(s, {.avr_targets = &targets});
  ASSERT_TRUE(r.processor);
  EXPECT_EQ(targets.loads(), 1);
  EXPECT_EQ(targets.boots(), 1);
}

// A sweep's worker keeps one MCU and reboots it per run: each run, gains and timer changed in
// turn, gives the host firmware's run of its own scenario bit for bit, as a fresh MCU did, so no
// state of the run before leaks into it.
TEST(ProcessorInTheLoop, OneMcuRebootedPerRunGivesEachRunsHostFirmwareBitForBit) {
  AvrTargets targets;
  const std::vector<std::string> runs = {
      "[controller]\nkind = \"pd_microcontroller\"\nkp_v_per_m = 1200\n",
      "[controller]\nkind = \"pd_microcontroller\"\nkp_v_per_m = 700\nsample_period_s = 2e-3\n",
      "",
  };
  for (const std::string& text : runs) {
    const SimulationResult sil = Simulate(OnTarget(text, "host"));
    const SimulationResult pil = Simulate(OnTarget(text, "atmega328p"), {.avr_targets = &targets});
    ASSERT_GT(sil.signals.size(), 1000u);
    EXPECT_TRUE(SignalsToCsv(pil.signals) == SignalsToCsv(sil.signals)) << text;
    ASSERT_TRUE(pil.processor);
    EXPECT_EQ(pil.processor->samples, pil.counters.controller_samples) << text;
  }
  EXPECT_EQ(targets.loads(), 1);
  EXPECT_EQ(targets.boots(), 3);
}

// Validate builds no MCU, yet refuses what the load would: a period the timer cannot make, a
// missing ELF.
TEST(ProcessorInTheLoop, ValidateChecksTheElfWithoutLoadingIt) {
  Scenario s = OnTarget("", "atmega328p");
  auto& o = std::get<MicrocontrollerPdOptions>(s.controller);
  o.sample_period_s = 1.23e-3;  // 19,680 cycles: no prescaler divides it into 1..256
  try {
    s.Validate();
    ADD_FAILURE() << "a period timer 2 cannot make was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("timer 2"));
  }
  o.sample_period_s = 1e-3;
  s.Validate();
  o.firmware_elf = "/nonexistent/firmware.elf";
  try {
    s.Validate();
    ADD_FAILURE() << "a missing ELF was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/firmware.elf is missing"));
  }
}

TEST(ProcessorInTheLoop, MetricsJsonCarriesTheCycles) {
  const Scenario s = OnTarget("", "atmega328p");
  const SimulationResult r = Simulate(s);
  const auto j = RunMetricsJson(s, r, ComputeMetrics(r.signals, s.reference, true));
  const auto& p = j.at("controller").at("processor");
  EXPECT_EQ(p.at("mcu"), "atmega328p");
  EXPECT_EQ(p.at("cycles_per_sample_period"), 16000);
  EXPECT_EQ(p.at("cycles_per_sample_max"), r.processor->max_cycles);
  EXPECT_EQ(p.at("cpu_load_max"), r.processor->max_load());
  EXPECT_GT(p.at("latency_cycles_max").get<long>(), 13 * 128);  // one ADC conversion
}

TEST(ProcessorInTheLoop, TargetWithoutFirmwareIsRefused) {
  const std::string e = ErrorOf("[controller]\ntarget = \"atmega328p\"\n");
  EXPECT_THAT(e, HasSubstr("s.toml:2:"));
  EXPECT_THAT(e, HasSubstr("target"));
  EXPECT_THAT(e, HasSubstr("firmware = true"));
}

TEST(ProcessorInTheLoop, AKindTheFirmwareLacksIsRefused) {
  EXPECT_THAT(ErrorOf("[controller]\nkind = \"state_feedback_microcontroller\"\nfirmware = "
                      "true\ntarget = \"atmega328p\"\n"),
              HasSubstr("cannot run on the firmware (firmware/hs_pid.c): it is a PID"));
  const std::string continuous =
      ErrorOf("[controller]\nkind = \"pd_continuous\"\ntarget = \"atmega328p\"\n");
  EXPECT_THAT(continuous, HasSubstr("target"));
  EXPECT_THAT(continuous, HasSubstr("has no firmware"));
  EXPECT_THAT(ErrorOf("[controller]\nfirmware = true\ntarget = \"pic18f458\"\n"),
              HasSubstr("allowed: host"));
}

TEST(ProcessorInTheLoop, AMissingElfIsRefusedWithItsKey) {
  const std::string e = ErrorOf(
      "[controller]\nfirmware = true\ntarget = \"atmega328p\"\nfirmware_elf = \"nope.elf\"\n");
  EXPECT_THAT(e, HasSubstr("s.toml:4:"));
  EXPECT_THAT(e, HasSubstr("firmware_elf"));
  EXPECT_THAT(e, HasSubstr("nope.elf is missing"));
  EXPECT_THAT(ErrorOf("[controller]\nfirmware_elf = \"x.elf\"\n"),
              HasSubstr("needs target = \"atmega328p\""));
}

TEST(ProcessorInTheLoop, WhatTheAtmegaCannotDoIsRefused) {
  EXPECT_THAT(ErrorOf("[controller]\nfirmware = true\ntarget = \"atmega328p\"\nsample_period_s "
                      "= 0.01\n"),
              HasSubstr("sample_period_s = 0.01 s is 160000 cycles"));
  EXPECT_THAT(ErrorOf("[sensor]\nadc_bits = 12\n[controller]\nfirmware = true\ntarget = "
                      "\"atmega328p\"\n"),
              HasSubstr("ADC has 10 bits"));
}

TEST(ProcessorInTheLoop, TheBuildsElfIsTheDefault) {
  const Scenario s = OnTarget("", "atmega328p");
  const auto& o = std::get<MicrocontrollerPdOptions>(s.controller);
  EXPECT_EQ(o.firmware_target, FirmwareTarget::kAtmega328p);
  EXPECT_TRUE(o.firmware_elf.empty());
  EXPECT_EQ(ReadAvrFirmwareInfo(DefaultAvrFirmwarePath()).mcu, "atmega328p");
}

}  // namespace
}  // namespace hydroservo
