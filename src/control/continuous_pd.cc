#include "control/continuous_pd.h"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace hydroservo {

void ContinuousPdOptions::Validate() const {
  if (!std::isfinite(kp_v_per_m) || kp_v_per_m < 0.0)
    throw std::invalid_argument(
        fmt::format("controller kp_v_per_m = {:g} must be >= 0", kp_v_per_m));
  if (!std::isfinite(kd_v_s_per_m) || kd_v_s_per_m < 0.0)
    throw std::invalid_argument(
        fmt::format("controller kd_v_s_per_m = {:g} must be >= 0", kd_v_s_per_m));
  if (!(output_limit_v > 0.0) || !std::isfinite(output_limit_v))
    throw std::invalid_argument(
        fmt::format("controller output_limit_v = {:g} must be > 0", output_limit_v));
}

}  // namespace hydroservo
