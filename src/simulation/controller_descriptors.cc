#include "simulation/controller_descriptors.h"

#include "model/overloaded.h"

namespace hydroservo {

void AddLawGains(const LawOptions& o, NamedValues& g) {
  switch (o.kind) {
    case LawKind::kPid:
      g.Set("kp_v_per_m", o.kp_v_per_m);
      g.Set("ki_v_per_m_s", o.ki_v_per_m_s);
      g.Set("kd_v_s_per_m", o.kd_v_s_per_m);
      break;
    case LawKind::kStateFeedback:
      g.Set("kx_v_per_m", o.kx_v_per_m);
      g.Set("kv_v_s_per_m", o.kv_v_s_per_m);
      g.Set("kpl_v_per_pa", o.kpl_v_per_pa);
      break;
    case LawKind::kSlidingMode:
      g.Set("lambda_per_s", o.lambda_per_s);
      g.Set("switching_gain_v", o.switching_gain_v);
      g.Set("boundary_layer_m_s", o.boundary_layer_m_s);
      g.Set("velocity_gain_m_s_per_v", o.velocity_gain_m_s_per_v);
      return;  // no feedforward: its equivalent control is one
    case LawKind::kFeedbackLinearization:
      g.Set("linearization_gain_per_s", o.linearization_gain_per_s);
      return;
  }
  g.Set("velocity_feedforward_v_s_per_m", o.velocity_feedforward_v_s_per_m);
  g.Set("acceleration_feedforward_v_s2_per_m", o.acceleration_feedforward_v_s2_per_m);
}

std::optional<ControllerOptions> ControllerNamed(std::string_view kind) {
  std::optional<ControllerOptions> named;
  ForEachControllerKind([&](const auto& o) {
    if (!named && DescriptorOf<decltype(o)>::Name(o) == kind) named = o;
  });
  return named;
}

std::string ControllerKind(const ControllerOptions& c) {
  return std::visit([](const auto& o) { return DescriptorOf<decltype(o)>::Name(o); }, c);
}

NamedValues ControllerGains(const ControllerOptions& c) {
  NamedValues g;
  std::visit([&g](const auto& o) { DescriptorOf<decltype(o)>::AddGains(o, g); }, c);
  return g;
}

std::string DescribeController(const Scenario& s) {
  return std::visit([&s](const auto& o) { return DescriptorOf<decltype(o)>::Describe(o, s); },
                    s.controller);
}

const SampleTiming* SampleTimingOf(const ControllerOptions& c) {
  return std::visit([](const auto& o) { return DescriptorOf<decltype(o)>::Timing(o); }, c);
}

std::optional<PositionGains> PositionGainsOf(const ControllerOptions& c) {
  return std::visit([](const auto& o) { return DescriptorOf<decltype(o)>::PositionLoop(o); }, c);
}

void SetPositionGains(ControllerOptions& c, double kp, double ki, double kd) {
  std::visit([=](auto& o) { DescriptorOf<decltype(o)>::SetPositionGains(o, kp, ki, kd); }, c);
}

std::optional<ComparedController> ComparedOf(const ControllerOptions& c) {
  return std::visit([](const auto& o) { return DescriptorOf<decltype(o)>::Compared(o); }, c);
}

std::vector<ControllerKindInfo> ControllerKinds() {
  std::vector<ControllerKindInfo> kinds;
  ForEachControllerKind([&kinds](const auto& o) {
    using D = DescriptorOf<decltype(o)>;
    ControllerKindInfo info{D::Name(o), D::Summary(o), {}};
    D::ForEachKey(
        o, Overloaded{[&info](const auto& keys, const auto& part) {
                        for (const auto& k : keys)
                          info.keys.push_back({std::string(k.key), std::string(k.unit), k.Rule(),
                                               k.Value(part), std::string(k.description)});
                      },
                      [&info](const TextKey& k, const std::string& value) {
                        info.keys.push_back({std::string(k.key), "", std::string(k.rule),
                                             value.empty() ? std::string(k.unset) : value,
                                             std::string(k.description)});
                      }});
    kinds.push_back(std::move(info));
  });
  return kinds;
}

}  // namespace hydroservo
