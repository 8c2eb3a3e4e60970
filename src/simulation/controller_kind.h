#pragma once
// What every `[controller]` kind's descriptor (one header per kind, registered in
// controller_descriptors.h) says of itself, and the parts kinds share.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "simulation/controller_keys.h"
#include "simulation/named_values.h"
#include "simulation/scenario.h"

namespace hydroservo {

/// Specialized per ControllerOptions alternative O with:
///   static std::vector<O> Defaults();             one per [controller] kind it serves, the
///                                                 reader's defaults (a law's for the default
///                                                 plant)
///   static std::string Name(const O&);            the [controller] kind
///   static std::string Summary(const O&);         the docs' one line: what it runs
///   static std::string Describe(const O&, const Scenario&);  simulate's "controller" line
///   static void AddGains(const O&, NamedValues&);  every gain it runs with, by key
///   static const SampleTiming* Timing(const O&);   null for a continuous or open-loop kind
///   template <class Self, class Sink> static void ForEachKey(Self& o, Sink&& sink);
///       every key, in the written order: sink(keys, part) per key table (keys a
///       std::span<const ControllerKey<P>>, part the P in o), sink(TextKey, value) per name key
///   static std::optional<PositionGains> PositionLoop(const O&);  its PD or PID, for tune
///   static void SetPositionGains(O&, double kp, double ki, double kd);  tune's trial gains
///   static std::optional<ComparedController> Compared(const O&);  compare's own row
template <class O>
struct ControllerDescriptor;

/// A controller's position PD or PID, as tune scales and reports it.
struct PositionGains {
  double kp_v_per_m = 0.0, ki_v_per_m_s = 0.0, kd_v_s_per_m = 0.0;
  bool integral = false;  ///< the PID family (its Ki tuned too), else the PD
  double velocity_feedforward_v_s_per_m = 0.0;
};

/// The sampled position loop compare runs as the file's own row, in floating point on the host,
/// and the family it stands for: its law, or nullopt for the PD.
struct ComparedController {
  std::optional<LawKind> law;
  ControllerOptions run;
};

/// The options in floating point on the host: a firmware kind's firmware off.
template <class O>
O WithoutFirmware(O o) {
  o.firmware = false;
  o.firmware_target = FirmwareTarget::kHost;
  return o;
}

/// A `[controller]` key whose value is a name or a path (anti_windup, target, firmware_elf).
struct TextKey {
  std::string_view key, rule, description;
  /// The docs' default when the value is "": the key is written only when set.
  std::string_view unset = {};
};

/// `target` and `firmware_elf`: where a firmware kind's firmware runs.
template <class O, class Sink>
void ForEachFirmwareTargetKey(const O& o, Sink&& sink) {
  sink(TextKey{"target", "host or atmega328p",
               "where the firmware runs: on the host, or its ELF on simavr"},
       std::string(ToString(o.firmware_target)));
  sink(TextKey{"firmware_elf", "a path", "the ATmega328P's ELF (target = \"atmega328p\")",
               "the build's own"},
       o.firmware_elf);
}

/// A law's keys: its table, then a PID's anti_windup.
template <class Law, class Sink>
void ForEachLawKey(Law& law, Sink&& sink) {
  sink(LawKeys(law.kind), law);
  if (law.kind == LawKind::kPid)
    sink(TextKey{"anti_windup", "none, clamping or back_calculation", "the integral's anti-windup"},
         ToString(law.anti_windup));
}

/// Every gain a law runs with, by key.
void AddLawGains(const LawOptions& o, NamedValues& g);

}  // namespace hydroservo
