#pragma once
// The paper's "digital delay line": a command computed at sample k leaves at sample k + N.

#include <cstddef>
#include <optional>
#include <vector>

namespace hydroservo {

class DelayLine {
 public:
  explicit DelayLine(int samples) : slots_(static_cast<std::size_t>(samples), 0.0) {}
  /// Puts in the newest value and returns the one that leaves now (the value itself for N = 0).
  double Push(double value) {
    if (slots_.empty()) return value;
    const double out = slots_[head_];
    slots_[head_] = value;
    if (++head_ == slots_.size()) head_ = 0;
    return out;
  }
  /// The value the next Push returns, known already when N > 0.
  std::optional<double> Next() const {
    if (slots_.empty()) return std::nullopt;
    return slots_[head_];
  }

 private:
  std::vector<double> slots_;
  std::size_t head_ = 0;
};

}  // namespace hydroservo
