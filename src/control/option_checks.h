#pragma once
// The checks every controller's options run on their numbers; messages name the key and the rule.

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace hydroservo {

inline void RequireFinite(const char* key, double v) {
  if (!std::isfinite(v))
    throw std::invalid_argument(fmt::format("controller {} = {:g} must be finite", key, v));
}

inline void RequireNonNegative(const char* key, double v) {
  if (!(v >= 0.0) || !std::isfinite(v))
    throw std::invalid_argument(fmt::format("controller {} = {:g} must be >= 0", key, v));
}

inline void RequirePositive(const char* key, double v) {
  if (!(v > 0.0) || !std::isfinite(v))
    throw std::invalid_argument(fmt::format("controller {} = {:g} must be > 0", key, v));
}

}  // namespace hydroservo
