#pragma once
// `<law>_microcontroller` and `<law>_continuous` for each law (pid, state_feedback,
// sliding_mode, feedback_linearization): one alternative per timing, one kind name per law.

#include <fmt/format.h>

#include "simulation/controller_kind.h"

namespace hydroservo {

/// A PID law's gains; nullopt for another law, which has no PD or PID gains to tune.
inline std::optional<PositionGains> PidGains(const LawOptions& law) {
  if (law.kind != LawKind::kPid) return std::nullopt;
  return PositionGains{law.kp_v_per_m, law.ki_v_per_m_s, law.kd_v_s_per_m, true,
                       law.velocity_feedforward_v_s_per_m};
}

inline void SetPidGains(LawOptions& law, double kp, double ki, double kd) {
  law.kp_v_per_m = kp, law.ki_v_per_m_s = ki, law.kd_v_s_per_m = kd;
}

/// Each law's options, designed for the default plant as the reader designs them.
template <class O>
std::vector<O> LawDefaults() {
  std::vector<O> all;
  for (LawKind law : {LawKind::kPid, LawKind::kStateFeedback, LawKind::kSlidingMode,
                      LawKind::kFeedbackLinearization}) {
    O o;
    o.law = DesignLaw(law, PlantParameters{});
    all.push_back(o);
  }
  return all;
}

template <>
struct ControllerDescriptor<MicrocontrollerLawOptions> {
  using O = MicrocontrollerLawOptions;
  static std::vector<O> Defaults() { return LawDefaults<O>(); }
  static std::string Name(const O& o) { return ToString(o.law.kind) + "_microcontroller"; }
  static std::string Summary(const O& o) {
    return "the " + ToString(o.law.kind) + " law, sampled by the microcontroller";
  }
  static std::string Describe(const O& o, const Scenario& s) {
    return fmt::format("microcontroller {}: {:g} Hz, delay {} sample(s), {}-bit ADC, {}-bit PWM",
                       ToString(o.law.kind), 1.0 / o.sample_period_s, o.delay_samples,
                       s.sensor.adc_bits, o.dac_bits);
  }
  static void AddGains(const O& o, NamedValues& g) { AddLawGains(o.law, g); }
  static const SampleTiming* Timing(const O& o) { return &o; }
  template <class Self, class Sink>
  static void ForEachKey(Self& o, Sink&& sink) {
    ForEachLawKey(o.law, sink);
    sink(SampleTimingKeys(), o.timing());
    sink(MicrocontrollerLawKeys(), o);
    sink(FirmwareKeys<O>(), o);
    ForEachFirmwareTargetKey(o, sink);
  }
  static std::optional<PositionGains> PositionLoop(const O& o) { return PidGains(o.law); }
  static void SetPositionGains(O& o, double kp, double ki, double kd) {
    SetPidGains(o.law, kp, ki, kd);
  }
  static std::optional<ComparedController> Compared(const O& o) {
    return ComparedController{o.law.kind, WithoutFirmware(o)};
  }
};

template <>
struct ControllerDescriptor<ContinuousLawOptions> {
  using O = ContinuousLawOptions;
  static std::vector<O> Defaults() { return LawDefaults<O>(); }
  static std::string Name(const O& o) { return ToString(o.law.kind) + "_continuous"; }
  static std::string Summary(const O& o) {
    return "the " + ToString(o.law.kind) + " law in continuous time";
  }
  static std::string Describe(const O& o, const Scenario&) {
    return fmt::format("continuous {}", ToString(o.law.kind));
  }
  static void AddGains(const O& o, NamedValues& g) { AddLawGains(o.law, g); }
  static const SampleTiming* Timing(const O&) { return nullptr; }
  template <class Self, class Sink>
  static void ForEachKey(Self& o, Sink&& sink) {
    ForEachLawKey(o.law, sink);
  }
  static std::optional<PositionGains> PositionLoop(const O& o) { return PidGains(o.law); }
  static void SetPositionGains(O& o, double kp, double ki, double kd) {
    SetPidGains(o.law, kp, ki, kd);
  }
  // compare runs microcontrollers: a continuous file has no row of its own.
  static std::optional<ComparedController> Compared(const O&) { return std::nullopt; }
};

}  // namespace hydroservo
