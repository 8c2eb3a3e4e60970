#include "control/firmware_gains.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

namespace hydroservo {
namespace {

int16_t Store(const char* name, double wanted, double scale,
              std::vector<GainQuantization>& report) {
  const double scaled = std::round(wanted * scale);
  if (!(std::abs(scaled) <= std::numeric_limits<int16_t>::max()))
    throw std::invalid_argument(fmt::format(
        "firmware gain {} = {:g} (firmware units) does not fit its format: at most {:g}", name,
        wanted, std::numeric_limits<int16_t>::max() / scale));
  const double stored = scaled / scale;
  report.push_back({name, wanted, stored, wanted == 0.0 ? 0.0 : (stored - wanted) / wanted});
  return static_cast<int16_t>(scaled);
}

}  // namespace

FirmwareGains ConvertGains(double kp, double ki, double kd, double tau_s,
                           const FirmwareScaling& s) {
  if (s.out_max < 1 || s.out_max > 2047)
    throw std::invalid_argument(fmt::format(
        "firmware output range {} PWM counts must be in [1, 2047] (dac_bits 1 to 11)", s.out_max));
  FirmwareGains g;
  const double per_count = s.metres_per_count / s.volts_per_count;  // V/m -> counts per count
  g.config.kp_q8 = Store("kp_q8", kp * per_count, 256.0, g.report);
  g.config.ki_q18 = Store("ki_q18", ki * per_count * s.sample_period_s, 262144.0, g.report);
  g.config.kd_q4 = Store("kd_q4", kd * per_count / s.sample_period_s, 16.0, g.report);
  const double pole = tau_s > 0.0 ? std::exp(-s.sample_period_s / tau_s) : 0.0;
  g.config.a_q12 = Store("a_q12", pole, 4096.0, g.report);
  g.config.out_max = static_cast<int16_t>(s.out_max);
  return g;
}

}  // namespace hydroservo
