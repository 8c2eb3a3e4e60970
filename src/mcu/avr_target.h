#pragma once
// The ATmega328P emulated by simavr (its library, Debian's libsimavr-dev) running the closed-loop
// firmware (firmware/avr/hs_avr_main.c), one sample at a time in lock step with the simulator.
// simavr's C API stays inside avr_target.cc; firmware/avr/hs_avr_link.h is the contract.

#include <cstdint>
#include <optional>
#include <string>

extern "C" {
#include "hs_pid.h"
}

struct avr_t;

namespace hydroservo {

/// Timer 2 in CTC mode: a compare interrupt every prescaler * (compare + 1) CPU cycles.
struct AvrSampleTimer {
  int clock_select;  ///< TCCR2B CS22:0, 1..7
  int prescaler;     ///< 1, 8, 32, 64, 128, 256 or 1024
  int compare;       ///< OCR2A, 0..255
};

/// The timer setting whose period is exactly `cycles` CPU cycles (the smallest prescaler that
/// gives it), or none when no prescaler and compare value make it.
std::optional<AvrSampleTimer> AvrSampleTimerFor(std::int64_t cycles);

/// What the ELF's .mmcu section declares (simavr's AVR_MCU macro).
struct AvrFirmwareInfo {
  std::string mcu;         ///< "atmega328p"
  std::uint32_t clock_hz;  ///< F_CPU
};

/// The ATmega328P build installed with this code (PREFIX/share/hydroservo/firmware beside the
/// CLI's PREFIX/bin or the module's PREFIX/lib), else the one CMake built (its path compiled in).
std::string DefaultAvrFirmwarePath();

/// Reads the MCU and clock an ELF declares.
/// @throws std::invalid_argument naming the path when it is missing, is no AVR ELF, or declares
///         no MCU or clock.
AvrFirmwareInfo ReadAvrFirmwareInfo(const std::string& path);

/// One sample on the MCU.
struct AvrSample {
  std::int16_t command_counts;  ///< +-OCR1A, negative when the direction bit is set
  std::int64_t busy_cycles;     ///< cycles the CPU ran (not asleep) for this sample
  std::int64_t latency_cycles;  ///< from the timer's interrupt to the outputs written, asleep
                                ///< again (the ADC conversion included)
};

/// What loading the ELF for a run at `sample_period_s` checks, without loading it into simavr: an
/// ELF for the atmega328p whose clock the timer divides into that period.
/// @throws std::invalid_argument as AvrTarget's constructor and Boot do, before the boot.
AvrFirmwareInfo CheckAvrFirmware(const std::string& elf_path, double sample_period_s);

class AvrTarget {
 public:
  /// Loads the ELF into a new ATmega328P, not booted yet (Boot).
  /// @throws std::invalid_argument when the ELF is missing or not for the ATmega328P.
  explicit AvrTarget(const std::string& elf_path);
  /// Loads the ELF, then Boot(config, sample_period_s).
  AvrTarget(const std::string& elf_path, const hs_pid_config& config, double sample_period_s);
  ~AvrTarget();
  AvrTarget(const AvrTarget&) = delete;
  AvrTarget& operator=(const AvrTarget&) = delete;

  /// Writes `config` and the timer setting for `sample_period_s` into the EEPROM, resets the MCU
  /// and runs it to its first sleep (boot done): what ran before leaves nothing but SRAM the
  /// firmware's start-up code clears, as a programmer's flashing and a power-on would.
  /// @throws std::invalid_argument when the sample period is no whole timer period at its clock,
  ///         or when the firmware stops at boot.
  void Boot(const hs_pid_config& config, double sample_period_s);

  /// Puts the ADC reading on ADC0 and the reference in the mailbox, runs the MCU through its
  /// next timer interrupt until the step has written the outputs and the CPU sleeps again.
  /// @throws std::runtime_error when the firmware overruns the sample period, crashes or stops.
  AvrSample Sample(std::int16_t measured_counts, std::int16_t reference_counts);

  std::uint32_t clock_hz() const { return clock_hz_; }
  std::int64_t period_cycles() const { return period_cycles_; }

 private:
  /// simavr's sleep hook: counts the cycles it skips instead of sleeping in wall-clock time.
  static void CountSleep(avr_t* avr, std::uint64_t cycles);
  void RunUntilAsleep(std::uint8_t samples_done, std::int64_t limit_cycles, const char* what);

  avr_t* avr_ = nullptr;
  std::string elf_path_;
  std::uint32_t clock_hz_ = 0;
  std::int64_t period_cycles_ = 0;
  std::uint64_t slept_cycles_ = 0;
  std::uint8_t samples_done_ = 0;
  std::int64_t last_wake_cycle_ = -1;  // the timer's interrupt woke the CPU
  std::int64_t asleep_cycle_ = -1;     // the CPU went back to sleep
  long samples_ = 0;
};

}  // namespace hydroservo
