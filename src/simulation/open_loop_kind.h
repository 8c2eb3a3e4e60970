#pragma once
// `open_loop`: the valve command follows [command]; no keys of its own.

#include <stdexcept>

#include "simulation/controller_kind.h"

namespace hydroservo {

template <>
struct ControllerDescriptor<OpenLoopOptions> {
  using O = OpenLoopOptions;
  static std::vector<O> Defaults() { return {O{}}; }
  static std::string Name(const O&) { return "open_loop"; }
  static std::string Summary(const O&) {
    return "the valve command follows [command]; no feedback";
  }
  static std::string Describe(const O&, const Scenario&) { return "open loop"; }
  static void AddGains(const O&, NamedValues&) {}
  static const SampleTiming* Timing(const O&) { return nullptr; }
  template <class Self, class Sink>
  static void ForEachKey(Self&, Sink&&) {}
  static std::optional<PositionGains> PositionLoop(const O&) { return std::nullopt; }
  static void SetPositionGains(O&, double, double, double) {
    throw std::logic_error("tune: an open loop has no position gains");
  }
  static std::optional<ComparedController> Compared(const O&) { return std::nullopt; }
};

}  // namespace hydroservo
