#include "simulation/controller_keys.h"

#include <fmt/format.h>

namespace hydroservo {

std::string RuleText(KeyRule rule, int min, int max) {
  switch (rule) {
    case KeyRule::kFinite:
      return "finite";
    case KeyRule::kPositive:
      return "> 0";
    case KeyRule::kNonNegative:
      return ">= 0";
    case KeyRule::kWhole:
      return fmt::format("whole, in [{}, {}]", min, max);
    case KeyRule::kBoolean:
      return "true or false";
  }
  return "?";
}

std::string KeyText(double v) { return fmt::format("{:g}", v); }
std::string KeyText(int v) { return fmt::format("{}", v); }
std::string KeyText(bool v) { return v ? "true" : "false"; }

std::span<const ControllerKey<SampleTiming>> SampleTimingKeys() {
  using O = SampleTiming;
  static const ControllerKey<O> keys[] = {
      {"sample_period_s", "s", KeyRule::kPositive, &O::sample_period_s, "sample period T"},
      {"delay_samples", "", KeyRule::kWhole, &O::delay_samples,
       "samples of delay between a reading and its command (delay line)", 0, 1000},
      {"dac_bits", "", KeyRule::kWhole, &O::dac_bits,
       "PWM duty resolution, plus a direction bit; 0: no quantization", 0, 24},
      {"derivative_filter_time_constant_s", "s", KeyRule::kNonNegative,
       &O::derivative_filter_time_constant_s,
       "velocity filter tau of the filtered difference; 0: plain backward difference"},
  };
  return keys;
}

std::span<const ControllerKey<LawOptions>> LawKeys(LawKind kind) {
  using O = LawOptions;
#define HYDROSERVO_LAW_COMMON_KEYS                                                             \
  {"output_limit_v", "V", KeyRule::kPositive, &O::output_limit_v,                              \
   "saturation of the valve amplifier"},                                                       \
      {"velocity_feedforward_v_s_per_m", "V s/m", KeyRule::kFinite,                            \
       &O::velocity_feedforward_v_s_per_m, "feedforward of the reference's rate"},             \
  {                                                                                            \
    "acceleration_feedforward_v_s2_per_m", "V s^2/m", KeyRule::kFinite,                        \
        &O::acceleration_feedforward_v_s2_per_m, "feedforward of the reference's acceleration" \
  }
  static const ControllerKey<O> pid[] = {
      HYDROSERVO_LAW_COMMON_KEYS,
      {"kp_v_per_m", "V/m", KeyRule::kNonNegative, &O::kp_v_per_m, "proportional gain"},
      {"ki_v_per_m_s", "V/(m s)", KeyRule::kNonNegative, &O::ki_v_per_m_s, "integral gain"},
      {"kd_v_s_per_m", "V s/m", KeyRule::kNonNegative, &O::kd_v_s_per_m,
       "derivative gain, on the measured velocity"},
      {"tracking_time_s", "s", KeyRule::kPositive, &O::tracking_time_s,
       "back-calculation's tracking time Tt"},
  };
  static const ControllerKey<O> state_feedback[] = {
      HYDROSERVO_LAW_COMMON_KEYS,
      {"kx_v_per_m", "V/m", KeyRule::kFinite, &O::kx_v_per_m, "position error gain"},
      {"kv_v_s_per_m", "V s/m", KeyRule::kFinite, &O::kv_v_s_per_m, "velocity gain"},
      {"kpl_v_per_pa", "V/Pa", KeyRule::kFinite, &O::kpl_v_per_pa, "load pressure gain"},
  };
  static const ControllerKey<O> sliding_mode[] = {
      HYDROSERVO_LAW_COMMON_KEYS,
      {"lambda_per_s", "1/s", KeyRule::kPositive, &O::lambda_per_s, "sliding surface slope lambda"},
      {"switching_gain_v", "V", KeyRule::kNonNegative, &O::switching_gain_v, "switching gain K"},
      {"boundary_layer_m_s", "m/s", KeyRule::kPositive, &O::boundary_layer_m_s,
       "boundary layer phi of sat(s / phi)"},
      {"velocity_gain_m_s_per_v", "m/(s V)", KeyRule::kPositive, &O::velocity_gain_m_s_per_v,
       "K_v of the equivalent control"},
  };
  static const ControllerKey<O> feedback_linearization[] = {
      HYDROSERVO_LAW_COMMON_KEYS,
      {"linearization_gain_per_s", "1/s", KeyRule::kPositive, &O::linearization_gain_per_s,
       "gain k of the speed v* = r' + k (r - x)"},
  };
#undef HYDROSERVO_LAW_COMMON_KEYS
  switch (kind) {
    case LawKind::kPid:
      return pid;
    case LawKind::kStateFeedback:
      return state_feedback;
    case LawKind::kSlidingMode:
      return sliding_mode;
    case LawKind::kFeedbackLinearization:
      return feedback_linearization;
  }
  return {};
}

std::span<const ControllerKey<MicrocontrollerLawOptions>> MicrocontrollerLawKeys() {
  using O = MicrocontrollerLawOptions;
  static const ControllerKey<O> keys[] = {
      {"pressure_adc_bits", "", KeyRule::kWhole, &O::pressure_adc_bits,
       "load pressure ADC resolution over [-P_s, P_s]; 0: no quantization", 0, 24},
  };
  return keys;
}

std::span<const ControllerKey<PressCycleOptions>> PressCycleKeys() {
  using O = PressCycleOptions;
  static const ControllerKey<O> keys[] = {
      {"output_limit_v", "V", KeyRule::kPositive, &O::output_limit_v,
       "saturation of the valve amplifier"},
      {"kp_v_per_m", "V/m", KeyRule::kNonNegative, &O::kp_v_per_m, "position proportional gain"},
      {"ki_v_per_m_s", "V/(m s)", KeyRule::kNonNegative, &O::ki_v_per_m_s,
       "position integral gain"},
      {"kd_v_s_per_m", "V s/m", KeyRule::kNonNegative, &O::kd_v_s_per_m,
       "position derivative gain"},
      {"force_kp_v_per_n", "V/N", KeyRule::kPositive, &O::force_kp_v_per_n,
       "force proportional gain"},
      {"force_ki_v_per_n_s", "V/(N s)", KeyRule::kNonNegative, &O::force_ki_v_per_n_s,
       "force integral gain"},
      {"press_force_n", "N", KeyRule::kPositive, &O::press_force_n, "force setpoint"},
      {"contact_force_n", "N", KeyRule::kPositive, &O::contact_force_n,
       "force that switches to press; below press_force_n"},
      {"press_position_m", "m", KeyRule::kFinite, &O::press_position_m,
       "position that switches to press; inside the stroke"},
      {"dwell_s", "s", KeyRule::kNonNegative, &O::dwell_s, "dwell at the force"},
      {"dwell_band_n", "N", KeyRule::kPositive, &O::dwell_band_n,
       "|F - press_force_n| within this starts the dwell"},
      {"return_position_m", "m", KeyRule::kFinite, &O::return_position_m,
       "return target; inside the stroke"},
      {"return_speed_m_s", "m/s", KeyRule::kPositive, &O::return_speed_m_s, "return ramp speed"},
      {"decompression_s", "s", KeyRule::kNonNegative, &O::decompression_s,
       "force ramp to 0 before the return; 0: none"},
      {"decompression_rate_n_per_s", "N/s", KeyRule::kNonNegative, &O::decompression_rate_n_per_s,
       "the ramp as a rate instead; 0: none"},
  };
  return keys;
}

std::string ToString(AntiWindup a) {
  switch (a) {
    case AntiWindup::kNone:
      return "none";
    case AntiWindup::kClamping:
      return "clamping";
    case AntiWindup::kBackCalculation:
      return "back_calculation";
  }
  return "?";
}

}  // namespace hydroservo
