#pragma once
// The emulated MCUs a caller keeps across runs: each ELF loaded into simavr once, then booted
// afresh for every run (its gains and timer written, the MCU reset), as a bench keeps one board
// and reflashes its EEPROM between tests.

#include <map>
#include <memory>
#include <string>

#include "mcu/avr_target.h"

namespace hydroservo {

/// Owned by the caller of the runs (a test, one sweep worker): not shared between threads, and the
/// MCU Boot returns serves one run at a time.
class AvrTargets {
 public:
  /// The ATmega328P with the ELF at `elf_path`, loaded the first time it is asked for, booted
  /// with `config` and `sample_period_s` (AvrTarget::Boot). The reference stays valid while this
  /// lives; the next Boot of the same ELF reboots that MCU.
  /// @throws std::invalid_argument as AvrTarget's constructor and Boot do.
  AvrTarget& Boot(const std::string& elf_path, const hs_pid_config& config, double sample_period_s);

  int loads() const { return loads_; }  ///< ELFs loaded into simavr
  int boots() const { return boots_; }  ///< boots asked for, whether they succeeded or not

 private:
  std::map<std::string, std::unique_ptr<AvrTarget>> loaded_;
  int loads_ = 0;
  int boots_ = 0;
};

}  // namespace hydroservo
