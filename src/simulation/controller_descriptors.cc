#include "simulation/controller_descriptors.h"

#include <fmt/format.h>

namespace hydroservo {
namespace {

void AddPdGains(double kp_v_per_m, double kd_v_s_per_m, NamedValues& g) {
  g.Set("kp_v_per_m", kp_v_per_m);
  g.Set("kd_v_s_per_m", kd_v_s_per_m);
}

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

}  // namespace

std::string ControllerDescriptor<MicrocontrollerPdOptions>::Describe(const O& o,
                                                                     const Scenario& s) {
  return fmt::format(
      "microcontroller PD: Kp {:g} V/m, Kd {:g} V/(m/s), {:g} Hz, delay {} sample(s), {}-bit "
      "ADC, {}-bit PWM",
      o.kp_v_per_m, o.kd_v_s_per_m, 1.0 / o.sample_period_s, o.delay_samples, s.sensor.adc_bits,
      o.dac_bits);
}
void ControllerDescriptor<MicrocontrollerPdOptions>::AddGains(const O& o, NamedValues& g) {
  AddPdGains(o.kp_v_per_m, o.kd_v_s_per_m, g);
}

std::string ControllerDescriptor<ContinuousPdOptions>::Describe(const O& o, const Scenario&) {
  return fmt::format("continuous PD: Kp {:g} V/m, Kd {:g} V/(m/s)", o.kp_v_per_m, o.kd_v_s_per_m);
}
void ControllerDescriptor<ContinuousPdOptions>::AddGains(const O& o, NamedValues& g) {
  AddPdGains(o.kp_v_per_m, o.kd_v_s_per_m, g);
}

std::string ControllerDescriptor<MicrocontrollerLawOptions>::Describe(const O& o,
                                                                      const Scenario& s) {
  return fmt::format("microcontroller {}: {:g} Hz, delay {} sample(s), {}-bit ADC, {}-bit PWM",
                     ToString(o.law.kind), 1.0 / o.sample_period_s, o.delay_samples,
                     s.sensor.adc_bits, o.dac_bits);
}
void ControllerDescriptor<MicrocontrollerLawOptions>::AddGains(const O& o, NamedValues& g) {
  AddLawGains(o.law, g);
}

std::string ControllerDescriptor<ContinuousLawOptions>::Describe(const O& o, const Scenario&) {
  return fmt::format("continuous {}", ToString(o.law.kind));
}
void ControllerDescriptor<ContinuousLawOptions>::AddGains(const O& o, NamedValues& g) {
  AddLawGains(o.law, g);
}

std::string ControllerDescriptor<PressCycleOptions>::Describe(const O& o, const Scenario& s) {
  return fmt::format(
      "microcontroller press cycle: {:g} N for {:g} s, {:g} Hz, delay {} sample(s), {}-bit "
      "position ADC, {}-bit pressure ADCs, {}-bit PWM",
      o.press_force_n, o.dwell_s, 1.0 / o.sample_period_s, o.delay_samples, s.sensor.adc_bits,
      s.pressure_sensors.adc_bits, o.dac_bits);
}
void ControllerDescriptor<PressCycleOptions>::AddGains(const O& o, NamedValues& g) {
  g.Set("kp_v_per_m", o.kp_v_per_m);
  g.Set("ki_v_per_m_s", o.ki_v_per_m_s);
  g.Set("kd_v_s_per_m", o.kd_v_s_per_m);
  g.Set("force_kp_v_per_n", o.force_kp_v_per_n);
  g.Set("force_ki_v_per_n_s", o.force_ki_v_per_n_s);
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

}  // namespace hydroservo
