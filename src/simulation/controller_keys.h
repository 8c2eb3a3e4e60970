#pragma once
// Every `[controller]` key of every kind, one row each: key, unit, rule, description and the
// member it sets. The scenario reader and writer iterate these rows, ControllerKinds() lists them
// with their defaults (controller_descriptors.h, for Python and the docs), and a new key is
// one row here.

#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "simulation/scenario.h"

namespace hydroservo {

/// How the reader reads a key and what it admits.
enum class KeyRule { kFinite, kPositive, kNonNegative, kWhole, kBoolean };

/// A rule as ControllerKey::Rule() prints it; min and max bound a whole number.
std::string RuleText(KeyRule rule, int min, int max);
/// A key's value as the docs print it: "0.001", "10", "true".
std::string KeyText(double v);
std::string KeyText(int v);
std::string KeyText(bool v);

/// One key of the options struct O (or of a part of it: SampleTiming, LawOptions).
template <class O>
struct ControllerKey {
  std::string_view key;
  std::string_view unit;  ///< "" for a count or a switch
  KeyRule rule;
  std::variant<double O::*, int O::*, bool O::*> member;
  std::string_view description;
  int min = 0, max = 0;  ///< a whole number's range

  /// "> 0", ">= 0", "finite", "whole, in [0, 24]", "true or false".
  std::string Rule() const { return RuleText(rule, min, max); }
  /// The value in `o` as the docs print it.
  std::string Value(const O& o) const;
};

// GCC 12 at -O3 takes the visit's int and bool branches, never taken for a struct of doubles, for
// reads of its padding ("may be used uninitialized").
#if !defined(__clang__)  // clang (the fuzzers' compiler) has no such warning
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
template <class O>
std::string ControllerKey<O>::Value(const O& o) const {
  return std::visit([&o](auto m) { return KeyText(o.*m); }, member);
}
#if !defined(__clang__)
#pragma GCC diagnostic pop
#endif

/// The timing every sampled kind shares.
std::span<const ControllerKey<SampleTiming>> SampleTimingKeys();

/// The PD's gains and output limit: the same rows for pd_microcontroller and pd_continuous.
template <class O>
std::span<const ControllerKey<O>> PdKeys() {
  static const ControllerKey<O> keys[] = {
      {"kp_v_per_m", "V/m", KeyRule::kNonNegative, &O::kp_v_per_m, "proportional gain"},
      {"kd_v_s_per_m", "V s/m", KeyRule::kNonNegative, &O::kd_v_s_per_m,
       "derivative gain, on the measured velocity"},
      {"output_limit_v", "V", KeyRule::kPositive, &O::output_limit_v,
       "saturation of the valve amplifier"},
  };
  return keys;
}

/// `firmware`: the sampled PD's and PID's switch to the fixed-point C firmware (target and
/// firmware_elf, names, are read beside it).
template <class O>
std::span<const ControllerKey<O>> FirmwareKeys() {
  static const ControllerKey<O> keys[] = {
      {"firmware", "", KeyRule::kBoolean, &O::firmware,
       "run the fixed-point C firmware (firmware/hs_pid.c) in the loop"},
  };
  return keys;
}

/// A law's keys: output limit and feedforward, then the kind's own (anti_windup, a name, aside).
std::span<const ControllerKey<LawOptions>> LawKeys(LawKind kind);
/// A sampled law's own key besides its law's, timing's and firmware's: the pressure ADC.
std::span<const ControllerKey<MicrocontrollerLawOptions>> MicrocontrollerLawKeys();
/// press_cycle's keys besides its timing's.
std::span<const ControllerKey<PressCycleOptions>> PressCycleKeys();

/// "none", "clamping", "back_calculation": a PID's `anti_windup`.
std::string ToString(AntiWindup a);

}  // namespace hydroservo
