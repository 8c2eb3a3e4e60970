#include "mcu/avr_target.h"

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <optional>
#include <stdexcept>

#include <fmt/format.h>

extern "C" {
#include <avr_adc.h>
#include <avr_eeprom.h>
#include <sim_avr.h>
#include <sim_elf.h>
}

#include "avr/hs_avr_link.h"
#include "mcu/installed_file.h"

namespace hydroservo {
namespace {

constexpr std::array<int, 7> kTimer2Prescalers{1, 8, 32, 64, 128, 256, 1024};
constexpr std::uint16_t kElfMachineAvr = 83;  // EM_AVR

// simavr prints its traces on stdout and stderr through one process-wide logger: it is set once,
// to nothing, so that a run's output stays the simulator's own.
void QuietLogger(avr_t*, const int, const char*, va_list) {}

// simavr's ELF reader (libelf) and logger are process-wide: loads are serialized.
std::mutex& LoadMutex() {
  static std::mutex m;
  return m;
}

// The ELF header alone: a file that is no 32-bit AVR ELF is refused before simavr reads it.
void RequireAvrElf(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw std::invalid_argument(
        fmt::format("the AVR firmware {} is missing (or unreadable)", path));
  std::array<unsigned char, 20> h{};
  in.read(reinterpret_cast<char*>(h.data()), h.size());
  const bool elf = in.gcount() == static_cast<std::streamsize>(h.size()) && h[0] == 0x7f &&
                   h[1] == 'E' && h[2] == 'L' && h[3] == 'F' && h[4] == 1;
  if (!elf || (h[18] | (h[19] << 8)) != kElfMachineAvr)
    throw std::invalid_argument(fmt::format("{} is no AVR ELF file", path));
}

// Reads the ELF into `f` and checks its .mmcu section; the caller frees it with FreeFirmware.
void ReadFirmware(const std::string& path, elf_firmware_t& f) {
  RequireAvrElf(path);
  if (elf_read_firmware(path.c_str(), &f) != 0)
    throw std::invalid_argument(fmt::format("simavr cannot read the ELF {}", path));
}

void FreeFirmware(elf_firmware_t& f) {
  std::free(f.flash);
  std::free(f.eeprom);
  std::free(f.fuse);
  std::free(f.lockbits);
  for (std::uint32_t i = 0; i < f.symbolcount; ++i) std::free(f.symbol[i]);
  std::free(f.symbol);
}

AvrFirmwareInfo InfoOf(const elf_firmware_t& f, const std::string& path) {
  AvrFirmwareInfo info{f.mmcu, f.frequency};
  if (info.mcu.empty() || info.clock_hz == 0)
    throw std::invalid_argument(
        fmt::format("the ELF {} declares no MCU or clock: build it with simavr's AVR_MCU(F_CPU, "
                    "\"atmega328p\") "
                    "in its .mmcu section, as firmware/avr/hs_avr_main.c does",
                    path));
  return info;
}

// The input in millivolts that simavr's ADC converts to `counts` (v * 1023 / AVCC, rounded
// down): the smallest v with floor(v * 1023 / AVCC) = counts.
std::uint32_t MillivoltsFor(std::int16_t counts) {
  const std::uint32_t c =
      static_cast<std::uint32_t>(counts < 0 ? 0 : (counts > 1023 ? 1023 : counts));
  return (c * HS_AVR_AVCC_MV + 1022u) / 1023u;
}

void RequireAtmega328p(const AvrFirmwareInfo& info, const std::string& path) {
  if (info.mcu != "atmega328p")
    throw std::invalid_argument(
        fmt::format("the ELF {} is built for the {}, not for the atmega328p", path, info.mcu));
}

}  // namespace

std::optional<AvrSampleTimer> AvrSampleTimerFor(std::int64_t cycles) {
  for (std::size_t i = 0; i < kTimer2Prescalers.size(); ++i) {
    const int p = kTimer2Prescalers[i];
    if (cycles > 0 && cycles % p == 0 && cycles / p <= 256)
      return AvrSampleTimer{static_cast<int>(i) + 1, p, static_cast<int>(cycles / p) - 1};
  }
  return std::nullopt;
}

namespace {

// The timer setting of the period at this clock.
AvrSampleTimer SampleTimerFor(double sample_period_s, std::uint32_t clock_hz) {
  const double cycles = sample_period_s * clock_hz;
  const std::int64_t whole = std::llround(cycles);
  const std::optional<AvrSampleTimer> timer = AvrSampleTimerFor(whole);
  if (std::abs(cycles - static_cast<double>(whole)) > 1e-6 * cycles || !timer)
    throw std::invalid_argument(fmt::format(
        "sample period {:g} s is {:g} cycles at {:g} MHz: the ATmega328P's timer 2 makes "
        "prescaler (1, 8, 32, 64, 128, 256, 1024) x 1..256 cycles exactly, {:g} s to {:g} ms",
        sample_period_s, cycles, clock_hz * 1e-6, 1.0 / clock_hz, 262144e3 / clock_hz));
  return *timer;
}

}  // namespace

std::string DefaultAvrFirmwarePath() {
  // An installed tool or module (the .deb, cmake --install, a package unpacked anywhere) uses
  // the ELF installed with it, PREFIX/share/hydroservo/firmware; a build tree's the one it built.
  const std::filesystem::path built(HYDROSERVO_AVR_FIRMWARE);
  const std::optional<std::filesystem::path> installed = InstalledBeside(
      ThisCodesFile(), std::filesystem::path("share/hydroservo/firmware") / built.filename());
  return installed ? installed->string() : built.string();
}

AvrFirmwareInfo ReadAvrFirmwareInfo(const std::string& path) {
  const std::lock_guard<std::mutex> lock(LoadMutex());
  avr_global_logger_set(QuietLogger);
  elf_firmware_t f{};
  ReadFirmware(path, f);
  AvrFirmwareInfo info{};
  try {
    info = InfoOf(f, path);
  } catch (...) {
    FreeFirmware(f);
    throw;
  }
  FreeFirmware(f);
  return info;
}

AvrFirmwareInfo CheckAvrFirmware(const std::string& elf_path, double sample_period_s) {
  const AvrFirmwareInfo info = ReadAvrFirmwareInfo(elf_path);
  RequireAtmega328p(info, elf_path);
  SampleTimerFor(sample_period_s, info.clock_hz);
  return info;
}

AvrTarget::AvrTarget(const std::string& elf_path) : elf_path_(elf_path) {
  const std::lock_guard<std::mutex> lock(LoadMutex());
  avr_global_logger_set(QuietLogger);
  elf_firmware_t f{};
  ReadFirmware(elf_path, f);
  try {
    const AvrFirmwareInfo info = InfoOf(f, elf_path);
    RequireAtmega328p(info, elf_path);
    clock_hz_ = info.clock_hz;
    avr_ = avr_make_mcu_by_name("atmega328p");
    if (avr_ == nullptr) throw std::invalid_argument("simavr has no atmega328p core");
    avr_init(avr_);
    avr_->log = LOG_NONE;
    avr_load_firmware(avr_, &f);
    avr_->avcc = HS_AVR_AVCC_MV;
    avr_->custom.data = this;
    avr_->sleep = [](avr_t* avr, avr_cycle_count_t cycles) { CountSleep(avr, cycles); };
  } catch (...) {
    FreeFirmware(f);
    if (avr_ != nullptr) {
      avr_terminate(avr_);
      std::free(avr_);
    }
    throw;
  }
  FreeFirmware(f);
}

AvrTarget::AvrTarget(const std::string& elf_path, const hs_pid_config& config,
                     double sample_period_s)
    : AvrTarget(elf_path) {
  Boot(config, sample_period_s);
}

void AvrTarget::Boot(const hs_pid_config& config, double sample_period_s) {
  const AvrSampleTimer timer = SampleTimerFor(sample_period_s, clock_hz_);
  period_cycles_ = std::llround(sample_period_s * clock_hz_);
  std::array<std::uint8_t, HS_AVR_EEPROM_SIZE> ee{};
  const auto put16 = [&](unsigned offset, std::int16_t v) {
    ee[offset] = static_cast<std::uint8_t>(static_cast<std::uint16_t>(v) & 0xffu);
    ee[offset + 1] = static_cast<std::uint8_t>(static_cast<std::uint16_t>(v) >> 8);
  };
  put16(0, static_cast<std::int16_t>(HS_AVR_EEPROM_MAGIC));
  ee[2] = HS_AVR_EEPROM_VERSION;
  ee[HS_AVR_EEPROM_CLOCK_SELECT] = static_cast<std::uint8_t>(timer.clock_select);
  ee[HS_AVR_EEPROM_COMPARE] = static_cast<std::uint8_t>(timer.compare);
  put16(HS_AVR_EEPROM_CONFIG + 0, config.kp_q8);
  put16(HS_AVR_EEPROM_CONFIG + 2, config.ki_q18);
  put16(HS_AVR_EEPROM_CONFIG + 4, config.kd_q4);
  put16(HS_AVR_EEPROM_CONFIG + 6, config.a_q12);
  put16(HS_AVR_EEPROM_CONFIG + 8, config.out_max);
  avr_eeprom_desc_t desc{ee.data(), 0, static_cast<std::uint32_t>(ee.size())};
  avr_ioctl(avr_, AVR_IOCTL_EEPROM_SET, &desc);
  // The reset clears the I/O registers (GPIOR0's sample count too), the timers and the clock.
  avr_reset(avr_);
  slept_cycles_ = 0;
  samples_done_ = 0;
  last_wake_cycle_ = -1;
  asleep_cycle_ = -1;
  samples_ = 0;
  try {
    // Boot: the firmware reads its EEPROM, starts its timers and sleeps.
    RunUntilAsleep(0, 10 * period_cycles_ + 100000, "at boot");
  } catch (const std::runtime_error& e) {
    throw std::invalid_argument(fmt::format("the firmware {}: {}", elf_path_, e.what()));
  }
}

AvrTarget::~AvrTarget() {
  avr_terminate(avr_);
  std::free(avr_);
}

void AvrTarget::CountSleep(avr_t* avr, std::uint64_t cycles) {
  // simavr advances the clock by 1 + cycles after this hook.
  static_cast<AvrTarget*>(avr->custom.data)->slept_cycles_ += 1 + cycles;
}

void AvrTarget::RunUntilAsleep(std::uint8_t samples_done, std::int64_t limit_cycles,
                               const char* what) {
  const avr_cycle_count_t start = avr_->cycle;
  last_wake_cycle_ = -1;
  int state = avr_->state;
  while (!(state == cpu_Sleeping && avr_->data[HS_AVR_ADDR_GPIOR0] == samples_done)) {
    const int before = state;
    const std::uint64_t slept_before = slept_cycles_;
    state = avr_run(avr_);
    // The call that runs SLEEP also skips to the next timer event: the CPU fell asleep that many
    // cycles before the clock now reads.
    if (before != cpu_Sleeping && state == cpu_Sleeping)
      asleep_cycle_ = static_cast<std::int64_t>(avr_->cycle - (slept_cycles_ - slept_before));
    if (before == cpu_Sleeping && state == cpu_Running && last_wake_cycle_ < 0)
      last_wake_cycle_ = static_cast<std::int64_t>(avr_->cycle);
    if (state == cpu_Done || state == cpu_Crashed)
      throw std::runtime_error(fmt::format("the ATmega328P {} {} (cycle {}, pc 0x{:04x})",
                                           state == cpu_Done ? "stopped" : "crashed", what,
                                           avr_->cycle, avr_->pc));
    if (static_cast<std::int64_t>(avr_->cycle - start) > limit_cycles)
      throw std::runtime_error(
          fmt::format("the ATmega328P did not finish {} within {} cycles", what, limit_cycles));
  }
}

AvrSample AvrTarget::Sample(std::int16_t measured_counts, std::int16_t reference_counts) {
  // Inputs first: the MCU sleeps until its timer's next interrupt, and reads them after it.
  avr_raise_irq(avr_io_getirq(avr_, AVR_IOCTL_ADC_GETIRQ, ADC_IRQ_ADC0),
                MillivoltsFor(measured_counts));
  const auto ref = static_cast<std::uint16_t>(reference_counts);
  avr_->data[HS_AVR_ADDR_GPIOR1] = static_cast<std::uint8_t>(ref & 0xffu);
  avr_->data[HS_AVR_ADDR_GPIOR2] = static_cast<std::uint8_t>(ref >> 8);
  const std::int64_t previous_wake = last_wake_cycle_;
  const avr_cycle_count_t start = avr_->cycle;
  slept_cycles_ = 0;
  ++samples_done_;
  const std::string what = fmt::format("sample {}", samples_);
  RunUntilAsleep(samples_done_, 2 * period_cycles_, what.c_str());
  AvrSample s{};
  s.busy_cycles = static_cast<std::int64_t>(avr_->cycle - start - slept_cycles_);
  s.latency_cycles = asleep_cycle_ - last_wake_cycle_;
  if (s.latency_cycles >= period_cycles_)
    throw std::runtime_error(fmt::format(
        "the ATmega328P overran {}: its step ended {} cycles after the timer's interrupt, the "
        "sample period is {} cycles; the ADC's conversion alone takes about 1,664 of them, so "
        "make [controller] sample_period_s longer than the step's {:.3g} s",
        what, s.latency_cycles, period_cycles_, static_cast<double>(s.latency_cycles) / clock_hz_));
  if (samples_ > 0 && previous_wake >= 0 && last_wake_cycle_ - previous_wake != period_cycles_)
    throw std::runtime_error(fmt::format(
        "the ATmega328P's timer interrupts came {} cycles apart at {}, not the sample period's {}",
        last_wake_cycle_ - previous_wake, what, period_cycles_));
  ++samples_;
  const std::uint16_t duty = static_cast<std::uint16_t>(avr_->data[HS_AVR_ADDR_OCR1AL] |
                                                        (avr_->data[HS_AVR_ADDR_OCR1AH] << 8));
  const bool negative = (avr_->data[HS_AVR_ADDR_PORTB] >> HS_AVR_PORTB_DIRECTION_BIT) & 1u;
  s.command_counts = static_cast<std::int16_t>(negative ? -duty : duty);
  return s;
}

}  // namespace hydroservo
