#pragma once
// `pd_microcontroller` (the paper's PD, sampled) and `pd_continuous`.

#include <fmt/format.h>

#include "simulation/controller_kind.h"

namespace hydroservo {

template <>
struct ControllerDescriptor<MicrocontrollerPdOptions> {
  using O = MicrocontrollerPdOptions;
  static std::vector<O> Defaults() { return {O{}}; }
  static std::string Name(const O&) { return "pd_microcontroller"; }
  static std::string Summary(const O&) { return "the paper's PD, sampled by the microcontroller"; }
  static std::string Describe(const O& o, const Scenario& s) {
    return fmt::format(
        "microcontroller PD: Kp {:g} V/m, Kd {:g} V/(m/s), {:g} Hz, delay {} sample(s), {}-bit "
        "ADC, {}-bit PWM",
        o.kp_v_per_m, o.kd_v_s_per_m, 1.0 / o.sample_period_s, o.delay_samples, s.sensor.adc_bits,
        o.dac_bits);
  }
  static void AddGains(const O& o, NamedValues& g) {
    g.Set("kp_v_per_m", o.kp_v_per_m);
    g.Set("kd_v_s_per_m", o.kd_v_s_per_m);
  }
  static const SampleTiming* Timing(const O& o) { return &o; }
  template <class Self, class Sink>
  static void ForEachKey(Self& o, Sink&& sink) {
    sink(PdKeys<O>(), o);
    sink(SampleTimingKeys(), o.timing());
    sink(FirmwareKeys<O>(), o);
    ForEachFirmwareTargetKey(o, sink);
  }
  static std::optional<PositionGains> PositionLoop(const O& o) {
    return PositionGains{o.kp_v_per_m, 0.0, o.kd_v_s_per_m, false, 0.0};
  }
  static void SetPositionGains(O& o, double kp, double, double kd) {
    o.kp_v_per_m = kp, o.kd_v_s_per_m = kd;
  }
  static std::optional<ComparedController> Compared(const O& o) {
    return ComparedController{std::nullopt, WithoutFirmware(o)};
  }
};

template <>
struct ControllerDescriptor<ContinuousPdOptions> {
  using O = ContinuousPdOptions;
  static std::vector<O> Defaults() { return {O{}}; }
  static std::string Name(const O&) { return "pd_continuous"; }
  static std::string Summary(const O&) { return "the PD in continuous time, on the true motion"; }
  static std::string Describe(const O& o, const Scenario&) {
    return fmt::format("continuous PD: Kp {:g} V/m, Kd {:g} V/(m/s)", o.kp_v_per_m, o.kd_v_s_per_m);
  }
  static void AddGains(const O& o, NamedValues& g) {
    g.Set("kp_v_per_m", o.kp_v_per_m);
    g.Set("kd_v_s_per_m", o.kd_v_s_per_m);
  }
  static const SampleTiming* Timing(const O&) { return nullptr; }
  template <class Self, class Sink>
  static void ForEachKey(Self& o, Sink&& sink) {
    sink(PdKeys<O>(), o);
  }
  static std::optional<PositionGains> PositionLoop(const O& o) {
    return PositionGains{o.kp_v_per_m, 0.0, o.kd_v_s_per_m, false, 0.0};
  }
  static void SetPositionGains(O& o, double kp, double, double kd) {
    o.kp_v_per_m = kp, o.kd_v_s_per_m = kd;
  }
  // compare runs microcontrollers: a continuous file has no row of its own.
  static std::optional<ComparedController> Compared(const O&) { return std::nullopt; }
};

}  // namespace hydroservo
