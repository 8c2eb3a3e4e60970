#pragma once
// `press_cycle`: approach, press at a force, dwell and return, in the microcontroller.

#include <fmt/format.h>

#include "simulation/controller_kind.h"

namespace hydroservo {

/// The law a press cycle's position PID is on its approach and return: the PID of control_law.h
/// with the clamping anti-windup and no feedforward, in the cycle's microcontroller.
inline MicrocontrollerLawOptions ApproachLaw(const PressCycleOptions& c) {
  MicrocontrollerLawOptions o;
  o.law.kind = LawKind::kPid;
  o.law.kp_v_per_m = c.kp_v_per_m;
  o.law.ki_v_per_m_s = c.ki_v_per_m_s;
  o.law.kd_v_s_per_m = c.kd_v_s_per_m;
  o.law.output_limit_v = c.output_limit_v;
  o.law.anti_windup = AntiWindup::kClamping;
  o.law.velocity_feedforward_v_s_per_m = 0.0;
  o.timing() = c.timing();
  return o;
}

template <>
struct ControllerDescriptor<PressCycleOptions> {
  using O = PressCycleOptions;
  static std::vector<O> Defaults() { return {O{}}; }
  static std::string Name(const O&) { return "press_cycle"; }
  static std::string Summary(const O&) {
    return "approach, press at a force, dwell and return, in the microcontroller";
  }
  static std::string Describe(const O& o, const Scenario& s) {
    return fmt::format(
        "microcontroller press cycle: {:g} N for {:g} s, {:g} Hz, delay {} sample(s), {}-bit "
        "position ADC, {}-bit pressure ADCs, {}-bit PWM",
        o.press_force_n, o.dwell_s, 1.0 / o.sample_period_s, o.delay_samples, s.sensor.adc_bits,
        s.pressure_sensors.adc_bits, o.dac_bits);
  }
  static void AddGains(const O& o, NamedValues& g) {
    g.Set("kp_v_per_m", o.kp_v_per_m);
    g.Set("ki_v_per_m_s", o.ki_v_per_m_s);
    g.Set("kd_v_s_per_m", o.kd_v_s_per_m);
    g.Set("force_kp_v_per_n", o.force_kp_v_per_n);
    g.Set("force_ki_v_per_n_s", o.force_ki_v_per_n_s);
  }
  static const SampleTiming* Timing(const O& o) { return &o; }
  template <class Self, class Sink>
  static void ForEachKey(Self& o, Sink&& sink) {
    sink(SampleTimingKeys(), o.timing());
    sink(PressCycleKeys(), o);
  }
  // Its position loop is a PID with Ki, a PD without.
  static std::optional<PositionGains> PositionLoop(const O& o) {
    return PositionGains{o.kp_v_per_m, o.ki_v_per_m_s, o.kd_v_s_per_m, o.ki_v_per_m_s > 0.0, 0.0};
  }
  static void SetPositionGains(O& o, double kp, double ki, double kd) {
    o.kp_v_per_m = kp, o.ki_v_per_m_s = ki, o.kd_v_s_per_m = kd;
  }
  // Its position loop is its own PID until contact (a new user's press compared the paper's PD
  // where the file gave Kp 1000, Kd 0.5): pd when its Ki is 0.
  static std::optional<ComparedController> Compared(const O& o) {
    return ComparedController{o.ki_v_per_m_s == 0.0 ? std::nullopt : std::optional(LawKind::kPid),
                              WithoutFirmware(ApproachLaw(o))};
  }
};

}  // namespace hydroservo
