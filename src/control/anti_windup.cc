#include "control/anti_windup.h"

#include <algorithm>

namespace hydroservo {

double IntegralRateVPerS(const LawOptions& pid, double error, double command_v) {
  const double limit = pid.output_limit_v;
  double rate = pid.ki_v_per_m_s * error;
  if (pid.anti_windup == AntiWindup::kBackCalculation)
    rate += (std::clamp(command_v, -limit, limit) - command_v) / pid.tracking_time_s;
  const bool pushes_out = (command_v >= limit && error > 0) || (command_v <= -limit && error < 0);
  if (pid.anti_windup == AntiWindup::kClamping && pushes_out) rate = 0.0;
  return rate;
}

}  // namespace hydroservo
