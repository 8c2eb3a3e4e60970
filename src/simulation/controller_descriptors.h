#pragma once
// What each `[controller]` kind says of itself: its name, the line `simulate` prints for it, the
// gains reports list and its microcontroller timing. One ControllerDescriptor specialization per
// ControllerOptions alternative; the functions below visit them, so a kind added to the variant
// without its descriptor fails to compile here, not at run time. Its keys are in
// controller_keys.h.

#include <string>
#include <type_traits>

#include "simulation/named_values.h"
#include "simulation/scenario.h"

namespace hydroservo {

/// Specialized per kind with:
///   static std::string Name(const O&);            the [controller] kind
///   static std::string Describe(const O&, const Scenario&);  simulate's "controller" line
///   static void AddGains(const O&, NamedValues&);  every gain it runs with, by key
///   static const SampleTiming* Timing(const O&);   null for a continuous or open-loop kind
template <class O>
struct ControllerDescriptor;

template <>
struct ControllerDescriptor<MicrocontrollerPdOptions> {
  using O = MicrocontrollerPdOptions;
  static std::string Name(const O&) { return "pd_microcontroller"; }
  static std::string Describe(const O& o, const Scenario& s);
  static void AddGains(const O& o, NamedValues& g);
  static const SampleTiming* Timing(const O& o) { return &o; }
};

template <>
struct ControllerDescriptor<ContinuousPdOptions> {
  using O = ContinuousPdOptions;
  static std::string Name(const O&) { return "pd_continuous"; }
  static std::string Describe(const O& o, const Scenario& s);
  static void AddGains(const O& o, NamedValues& g);
  static const SampleTiming* Timing(const O&) { return nullptr; }
};

template <>
struct ControllerDescriptor<OpenLoopOptions> {
  using O = OpenLoopOptions;
  static std::string Name(const O&) { return "open_loop"; }
  static std::string Describe(const O&, const Scenario&) { return "open loop"; }
  static void AddGains(const O&, NamedValues&) {}
  static const SampleTiming* Timing(const O&) { return nullptr; }
};

template <>
struct ControllerDescriptor<MicrocontrollerLawOptions> {
  using O = MicrocontrollerLawOptions;
  static std::string Name(const O& o) { return ToString(o.law.kind) + "_microcontroller"; }
  static std::string Describe(const O& o, const Scenario& s);
  static void AddGains(const O& o, NamedValues& g);
  static const SampleTiming* Timing(const O& o) { return &o; }
};

template <>
struct ControllerDescriptor<ContinuousLawOptions> {
  using O = ContinuousLawOptions;
  static std::string Name(const O& o) { return ToString(o.law.kind) + "_continuous"; }
  static std::string Describe(const O& o, const Scenario& s);
  static void AddGains(const O& o, NamedValues& g);
  static const SampleTiming* Timing(const O&) { return nullptr; }
};

template <>
struct ControllerDescriptor<PressCycleOptions> {
  using O = PressCycleOptions;
  static std::string Name(const O&) { return "press_cycle"; }
  static std::string Describe(const O& o, const Scenario& s);
  static void AddGains(const O& o, NamedValues& g);
  static const SampleTiming* Timing(const O& o) { return &o; }
};

/// The descriptor of the alternative `o` holds.
template <class O>
using DescriptorOf = ControllerDescriptor<std::remove_cvref_t<O>>;

/// The [controller] kind of the options ("pd_microcontroller", "pid_continuous", ...).
std::string ControllerKind(const ControllerOptions& c);

/// Every gain the controller runs with, by its [controller] key, whether the file set it or the
/// reader designed it (a PID's velocity feedforward 1 / K_v, a state feedback's pole placement);
/// empty for the open loop.
NamedValues ControllerGains(const ControllerOptions& c);

/// simulate's "controller" line: the kind, its gains or setpoint, its timing and converters.
std::string DescribeController(const Scenario& s);

}  // namespace hydroservo
