#include "control/firmware_gains.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

namespace hydroservo {
namespace {

constexpr double kInt16Max = std::numeric_limits<int16_t>::max();
// The width of HS_INPUT_MAX = 2^11 - 1, the counts the gains are in, and of the widest input.
constexpr int kFirmwareGainBits = 11;
static_assert((1 << kFirmwareGainBits) - 1 == HS_INPUT_MAX);
constexpr int kFirmwareInputBits = kFirmwareGainBits + HS_INPUT_FRAC_BITS_MAX;

// A gain as key * per_unit firmware units, stored as round(firmware units * 2^q).
struct Format {
  const char* key;
  const char* unit;
  const char* field;
  double q_scale;   // 2^q
  double per_unit;  // firmware units per unit of the key
};

int16_t Store(const Format& f, double requested, std::vector<GainQuantization>& report) {
  const double scaled = std::round(requested * f.per_unit * f.q_scale);
  if (!(std::abs(scaled) <= kInt16Max))
    throw FirmwareGainError(
        f.key,
        fmt::format("{} = {:g} {} does not fit the firmware's {} (int16): at most {:g} {} "
                    "with this ADC, PWM and sample period",
                    f.key, requested, f.unit, f.field, kInt16Max / f.q_scale / f.per_unit, f.unit));
  const auto stored = static_cast<int16_t>(scaled);
  const double quantized = stored / f.q_scale / f.per_unit;
  report.push_back({f.key, f.unit, f.field, requested, stored, quantized,
                    requested == 0.0 ? 0.0 : (quantized - requested) / requested});
  return stored;
}

}  // namespace

std::string FirmwareObstacle::Message(bool designed) const {
  return fmt::format("{} = {}{} cannot run on the firmware (firmware/hs_pid.c): {}; set {}", key,
                     value, designed ? " (designed for the plant: the file does not set it)" : "",
                     why, fix);
}

std::optional<FirmwareObstacle> FindFirmwareObstacle(const MicrocontrollerLawOptions& o) {
  const LawOptions& l = o.law;
  if (l.kind != LawKind::kPid)
    return FirmwareObstacle{"kind", fmt::format("\"{}_microcontroller\"", ToString(l.kind)),
                            "it is a PID",
                            "kind = \"pid_microcontroller\" or \"pd_microcontroller\""};
  if (l.velocity_feedforward_v_s_per_m != 0.0)
    return FirmwareObstacle{"velocity_feedforward_v_s_per_m",
                            fmt::format("{:g} V s/m", l.velocity_feedforward_v_s_per_m),
                            "it has no feedforward", "velocity_feedforward_v_s_per_m = 0.0"};
  if (l.acceleration_feedforward_v_s2_per_m != 0.0)
    return FirmwareObstacle{"acceleration_feedforward_v_s2_per_m",
                            fmt::format("{:g} V s^2/m", l.acceleration_feedforward_v_s2_per_m),
                            "it has no feedforward", "acceleration_feedforward_v_s2_per_m = 0.0"};
  if (l.anti_windup != AntiWindup::kClamping)
    return FirmwareObstacle{
        "anti_windup", l.anti_windup == AntiWindup::kNone ? "\"none\"" : "\"back_calculation\"",
        "its integral is clamped", "anti_windup = \"clamping\""};
  return std::nullopt;
}

bool GainQuantization::lossy() const {
  return (requested != 0.0 && stored == 0) || !(std::abs(relative_error) <= 0.01);
}

FirmwareGains ConvertGains(double kp, double ki, double kd, double tau_s,
                           const FirmwareScaling& s) {
  if (s.out_max < 1 || s.out_max > 2047)
    throw std::invalid_argument(fmt::format(
        "firmware output range {} PWM counts must be in [1, 2047] (dac_bits 1 to 11)", s.out_max));
  FirmwareGains g;
  if (s.input_frac_bits < 0 || s.input_frac_bits > HS_INPUT_FRAC_BITS_MAX)
    throw std::invalid_argument(fmt::format("firmware input fraction bits {} must be in [0, {}]",
                                            s.input_frac_bits, HS_INPUT_FRAC_BITS_MAX));
  // V/m -> output counts per input count, the input counts 2^k ADC counts (hs_pid.h).
  const double per_count = std::ldexp(s.metres_per_count, s.input_frac_bits) / s.volts_per_count;
  const double t = s.sample_period_s;
  g.config.kp_q8 = Store({"kp_v_per_m", "V/m", "kp_q8", 256.0, per_count}, kp, g.report);
  g.config.ki_q18 =
      Store({"ki_v_per_m_s", "V/(m s)", "ki_q18", 262144.0, per_count * t}, ki, g.report);
  g.config.kd_q4 = Store({"kd_v_s_per_m", "V s/m", "kd_q4", 16.0, per_count / t}, kd, g.report);
  // The filter's pole a = exp(-T / tau) in Q12 (0 for tau = 0), reported as the tau it stands for.
  const double pole = tau_s > 0.0 ? std::exp(-t / tau_s) : 0.0;
  g.config.a_q12 = static_cast<int16_t>(std::lround(pole * 4096.0));
  const double a = g.config.a_q12 / 4096.0;
  const double tau_quantized = a == 0.0   ? 0.0
                               : a >= 1.0 ? std::numeric_limits<double>::infinity()
                                          : -t / std::log(a);
  g.report.push_back({"derivative_filter_time_constant_s", "s", "a_q12", tau_s, g.config.a_q12,
                      tau_quantized, tau_s == 0.0 ? 0.0 : (tau_quantized - tau_s) / tau_s});
  g.config.out_max = static_cast<int16_t>(s.out_max);
  g.config.input_frac_bits = static_cast<uint8_t>(s.input_frac_bits);
  return g;
}

FirmwareScaling LoopScaling(const MicrocontrollerLawOptions& o, const Potentiometer& sensor) {
  if (sensor.options().adc_bits == 0 || o.dac_bits == 0)
    throw std::invalid_argument(
        "controller firmware = true needs adc_bits > 0 and dac_bits > 0: the firmware works in "
        "counts");
  // hs_pid.h clamps its inputs to 0 .. 2^16 - 1: counts of a wider ADC above it would be read as
  // full scale, and the loop would stall there.
  const int adc_bits = sensor.options().adc_bits;
  if (adc_bits > kFirmwareInputBits)
    throw std::invalid_argument(
        fmt::format("[sensor] adc_bits = {} gives counts up to {}, but the firmware (firmware/"
                    "hs_pid.h) takes inputs of 0 .. {} counts ({} bits); set adc_bits <= {} or "
                    "firmware = false",
                    adc_bits, (1L << adc_bits) - 1, (1L << kFirmwareInputBits) - 1,
                    kFirmwareInputBits, kFirmwareInputBits));
  const int out_max = (1 << o.dac_bits) - 1;
  return {sensor.resolution_m(), o.law.output_limit_v / out_max, o.sample_period_s, out_max,
          std::max(0, adc_bits - kFirmwareGainBits)};
}

FirmwareGains FirmwareGainsFor(const MicrocontrollerLawOptions& o,
                               const PotentiometerOptions& sensor, double half_stroke_m) {
  const Potentiometer pot(sensor, half_stroke_m);
  return ConvertGains(o.law.kp_v_per_m, o.law.ki_v_per_m_s, o.law.kd_v_s_per_m,
                      o.derivative_filter_time_constant_s, LoopScaling(o, pot));
}

}  // namespace hydroservo
