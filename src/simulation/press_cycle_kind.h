#pragma once
// `press_cycle`: approach, press at a force, dwell and return, in the microcontroller.

#include <fmt/format.h>

#include "simulation/controller_kind.h"

namespace hydroservo {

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
};

}  // namespace hydroservo
