#pragma once
// Gains for the fixed-point firmware (firmware/hs_pid.h), converted on the host from engineering
// units, with the error that the fixed-point formats leave in each.

#include <string>
#include <vector>

extern "C" {
#include "hs_pid.h"
}

namespace hydroservo {

struct GainQuantization {
  std::string name;  ///< "kp_q8"
  double wanted;     ///< in the firmware's units (output counts per ...)
  double stored;     ///< what the integer stands for
  double relative_error;
};

struct FirmwareGains {
  hs_pid_config config;
  std::vector<GainQuantization> report;
};

struct FirmwareScaling {
  double metres_per_count;  ///< one ADC count of the potentiometer
  double volts_per_count;   ///< one PWM level
  double sample_period_s;
  int out_max;  ///< PWM counts at the output limit
};

/// Kp (V/m), Ki (V/(m s)), Kd (V s/m) and the derivative filter's time constant to the firmware's
/// Q formats (rounded to nearest).
/// @throws std::invalid_argument naming the gain, its value in the firmware's units and the
///         largest the format holds, when one does not fit.
FirmwareGains ConvertGains(double kp_v_per_m, double ki_v_per_m_s, double kd_v_s_per_m,
                           double derivative_filter_time_constant_s, const FirmwareScaling& s);

}  // namespace hydroservo
