#pragma once
// Every `[controller]` kind's descriptor, one header each, and what visits them. A kind is one
// ControllerOptions alternative (simulation/scenario.h) plus its descriptor header included here;
// the functions below visit the descriptors, so a kind added to the variant without its
// descriptor fails to compile here, not at run time.

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "simulation/controller_kind.h"
#include "simulation/law_kinds.h"
#include "simulation/open_loop_kind.h"
#include "simulation/pd_kinds.h"
#include "simulation/press_cycle_kind.h"

namespace hydroservo {

/// The descriptor of the alternative `o` holds.
template <class O>
using DescriptorOf = ControllerDescriptor<std::remove_cvref_t<O>>;

namespace controller_kinds_detail {
// Plain function templates, not nested lambdas over the index pack: clang 14 (the fuzzers'
// compiler) crashes on those.
template <class O, class F>
void ForEachDefault(F& f) {
  for (const O& o : ControllerDescriptor<O>::Defaults()) f(o);
}
template <class F, std::size_t... I>
void ForEachKind(F& f, std::index_sequence<I...>) {
  (ForEachDefault<std::variant_alternative_t<I, ControllerOptions>>(f), ...);
}
}  // namespace controller_kinds_detail

/// f(defaults) for every `[controller]` kind, in the variant's order: each alternative's
/// Defaults(), one per kind name.
template <class F>
void ForEachControllerKind(F&& f) {
  controller_kinds_detail::ForEachKind(
      f, std::make_index_sequence<std::variant_size_v<ControllerOptions>>{});
}

/// The defaults of the kind named `kind` (a law's designed for the default plant), nullopt when
/// no kind has that name.
std::optional<ControllerOptions> ControllerNamed(std::string_view kind);

/// The [controller] kind of the options ("pd_microcontroller", "pid_continuous", ...).
std::string ControllerKind(const ControllerOptions& c);

/// Every gain the controller runs with, by its [controller] key, whether the file set it or the
/// reader designed it (a PID's velocity feedforward 1 / K_v, a state feedback's pole placement);
/// empty for the open loop.
NamedValues ControllerGains(const ControllerOptions& c);

/// simulate's "controller" line: the kind, its gains or setpoint, its timing and converters.
std::string DescribeController(const Scenario& s);

/// The controller's position PD or PID (a press cycle's approach loop), nullopt for a kind with
/// none (the open loop, a law other than the PID).
std::optional<PositionGains> PositionGainsOf(const ControllerOptions& c);

/// Sets the position gains of a controller with a PositionLoop (a PD ignores ki).
/// @throws std::logic_error for the open loop.
void SetPositionGains(ControllerOptions& c, double kp, double ki, double kd);

/// What compare runs as the file's own row, nullopt for a continuous or open-loop kind.
std::optional<ComparedController> ComparedOf(const ControllerOptions& c);

/// A key as the docs list it.
struct ControllerKeyDoc {
  std::string key, unit, rule, default_value, description;
};

/// One `[controller] kind`: its name, what it runs, and every key it reads with its default.
struct ControllerKindInfo {
  std::string name;
  std::string description;
  std::vector<ControllerKeyDoc> keys;
};

/// Every `[controller] kind` the reader accepts, in the variant's order.
std::vector<ControllerKindInfo> ControllerKinds();

}  // namespace hydroservo
