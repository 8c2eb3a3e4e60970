#pragma once
// The paper's "digital delay line": a command computed at sample k leaves at sample k + N.

#include <algorithm>
#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>

#include "control/discrete_state.h"

namespace hydroservo {

class DelayLine {
 public:
  /// Declares its N slots, delay_line_1_v (the command that leaves next) to delay_line_N_v.
  /// @throws std::invalid_argument for N < 0.
  DelayLine(int samples, DiscreteStateLayout& layout)
      : first_(layout.states().size()),
        count_(static_cast<std::size_t>(samples < 0 ? 0 : samples)) {
    if (samples < 0)
      throw std::invalid_argument("controller delay_samples = " + std::to_string(samples) +
                                  " must be >= 0");
    for (std::size_t i = 1; i <= count_; ++i)
      layout.Declare("delay_line_" + std::to_string(i) + "_v", "V", 0.0);
  }
  /// Puts in the newest value and returns the one that leaves now (the value itself for N = 0).
  double Push(DiscreteState& x, double value) const {
    if (count_ == 0) return value;
    const auto slots = x.values.begin() + static_cast<std::ptrdiff_t>(first_);
    const double out = *slots;
    std::copy(slots + 1, slots + static_cast<std::ptrdiff_t>(count_), slots);
    slots[static_cast<std::ptrdiff_t>(count_ - 1)] = value;
    return out;
  }
  /// The value the next Push returns, known already when N > 0.
  std::optional<double> Next(const DiscreteState& x) const {
    if (count_ == 0) return std::nullopt;
    return x.values[first_];
  }

 private:
  std::size_t first_, count_;
};

}  // namespace hydroservo
