#include "control/sample_timing.h"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace hydroservo {

void SampleTiming::Validate() const {
  if (!(sample_period_s > 0.0) || !std::isfinite(sample_period_s))
    throw std::invalid_argument(
        fmt::format("controller sample_period_s = {:g} must be > 0", sample_period_s));
  if (delay_samples < 0 || delay_samples > 1000)
    throw std::invalid_argument(
        fmt::format("controller delay_samples = {} must be in [0, 1000]", delay_samples));
  if (dac_bits < 0 || dac_bits > 24)
    throw std::invalid_argument(
        fmt::format("controller dac_bits = {} must be in [0, 24] (0: no quantization)", dac_bits));
  if (!(derivative_filter_time_constant_s >= 0.0) ||
      !std::isfinite(derivative_filter_time_constant_s))
    throw std::invalid_argument(
        fmt::format("controller derivative_filter_time_constant_s = {:g} "
                    "must be >= 0",
                    derivative_filter_time_constant_s));
}

}  // namespace hydroservo
