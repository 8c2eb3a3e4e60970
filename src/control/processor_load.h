#pragma once
// The cost of the firmware on its processor, counted by the emulator (processor in the loop).

#include <cstdint>
#include <string>

namespace hydroservo {

struct ProcessorLoad {
  std::string mcu;                 ///< "atmega328p"
  double clock_hz = 0.0;           ///< f_cpu
  std::int64_t period_cycles = 0;  ///< f_cpu T_s: the cycles of one sample period
  long samples = 0;
  std::int64_t min_cycles = 0;  ///< fewest CPU cycles run (awake) in one sample
  std::int64_t max_cycles = 0;  ///< most
  double mean_cycles = 0.0;
  std::int64_t max_latency_cycles = 0;  ///< timer interrupt to outputs written, longest

  /// The CPU load at the sample rate, max_cycles / (f_cpu T_s).
  double max_load() const {
    return static_cast<double>(max_cycles) / static_cast<double>(period_cycles);
  }
  double mean_load() const { return mean_cycles / static_cast<double>(period_cycles); }

  void Add(std::int64_t cycles, std::int64_t latency_cycles) {
    min_cycles = samples == 0 || cycles < min_cycles ? cycles : min_cycles;
    max_cycles = cycles > max_cycles ? cycles : max_cycles;
    max_latency_cycles = latency_cycles > max_latency_cycles ? latency_cycles : max_latency_cycles;
    ++samples;
    mean_cycles += (static_cast<double>(cycles) - mean_cycles) / static_cast<double>(samples);
  }
};

}  // namespace hydroservo
