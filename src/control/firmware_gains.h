#pragma once
// Gains for the fixed-point firmware (firmware/hs_pid.h), converted on the host from engineering
// units, with the error that the fixed-point formats leave in each.

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

extern "C" {
#include "hs_pid.h"
}

#include "control/sampled_law.h"
#include "sensors/potentiometer.h"

namespace hydroservo {

/// One gain as the scenario asked for it and as the firmware stores it.
struct GainQuantization {
  std::string key;        ///< the scenario's key: "kp_v_per_m"
  std::string unit;       ///< its unit: "V/m"
  std::string field;      ///< the firmware's field, its Q format in the name: "kp_q8"
  double requested;       ///< in `unit`
  std::int16_t stored;    ///< the firmware's integer
  double quantized;       ///< what `stored` stands for, in `unit`
  double relative_error;  ///< (quantized - requested) / requested; 0 when requested is 0
  /// A requested gain stored as 0, or more than 1 % off: the firmware runs another loop.
  bool lossy() const;
};

struct FirmwareGains {
  hs_pid_config config;
  std::vector<GainQuantization> report;  ///< Kp, Ki, Kd, the derivative filter's tau
};

struct FirmwareScaling {
  double metres_per_count;  ///< one ADC count of the potentiometer
  double volts_per_count;   ///< one PWM level
  double sample_period_s;
  int out_max;  ///< PWM counts at the output limit
  /// k = adc_bits - 11 for a 12- to 16-bit ADC, 0 below: the gains are per 2^k ADC counts, the
  /// firmware's inputs counts in Qk (firmware/hs_pid.h).
  int input_frac_bits = 0;
};

/// A gain the firmware's format cannot hold; key() is the scenario's key, for the file's line.
class FirmwareGainError : public std::invalid_argument {
 public:
  FirmwareGainError(std::string key, const std::string& message)
      : std::invalid_argument(message), key_(std::move(key)) {}
  const std::string& key() const { return key_; }

 private:
  std::string key_;
};

/// A setting that firmware/hs_pid.c (a PID with clamping anti-windup and no feedforward) cannot
/// run, with the value it has and what to set instead.
struct FirmwareObstacle {
  std::string key;    ///< the scenario's key: "velocity_feedforward_v_s_per_m"
  std::string value;  ///< as the file would write it, with its unit: "94.19 V s/m"
  std::string why;    ///< "the firmware has no feedforward"
  std::string fix;    ///< "velocity_feedforward_v_s_per_m = 0"
  /// "KEY = VALUE[ (designed ...)] cannot run on the firmware (firmware/hs_pid.c): WHY; set FIX".
  /// `designed`: the file does not set the key, its value is the reader's design.
  std::string Message(bool designed) const;
};

/// The first setting of these options the firmware cannot run; nullopt when it can run them all.
std::optional<FirmwareObstacle> FindFirmwareObstacle(const MicrocontrollerLawOptions& o);

/// Kp (V/m), Ki (V/(m s)), Kd (V s/m) and the derivative filter's time constant to the firmware's
/// Q formats (rounded to nearest).
/// @throws FirmwareGainError naming the gain's key, its value and the largest the format holds, in
///         the scenario's units, when one does not fit; std::invalid_argument for an output range
///         outside [1, 2047] counts or input fraction bits outside [0, HS_INPUT_FRAC_BITS_MAX].
FirmwareGains ConvertGains(double kp_v_per_m, double ki_v_per_m_s, double kd_v_s_per_m,
                           double derivative_filter_time_constant_s, const FirmwareScaling& s);

/// The scaling of the firmware in a scenario's loop: the potentiometer's ADC, a PWM of dac_bits
/// bits over +-output_limit_v.
/// @throws std::invalid_argument without ADC or PWM quantization (the firmware works in counts),
///         or for an ADC wider than the firmware's inputs (16 bits).
FirmwareScaling LoopScaling(const MicrocontrollerLawOptions& o, const Potentiometer& sensor);

/// The gains the firmware runs with for these options, sensor and stroke.
/// @throws as ConvertGains and LoopScaling.
FirmwareGains FirmwareGainsFor(const MicrocontrollerLawOptions& o,
                               const PotentiometerOptions& sensor, double half_stroke_m);

}  // namespace hydroservo
