#include "io/scenario_toml.h"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "model/overloaded.h"

namespace hydroservo {
namespace {

// The shortest decimal that reads back as v, always a TOML float ("1000.0", "-0.0", "5e+06").
std::string Float(double v) {
  if (!std::isfinite(v))
    throw std::invalid_argument(fmt::format("a scenario file holds finite numbers, not {}", v));
  std::string text = fmt::format("{}", v);
  if (text.find_first_of(".e") == std::string::npos) text += ".0";
  return text;
}

class TomlWriter {
 public:
  void Table(std::string_view name) {
    text_ += fmt::format("{}[{}]\n", text_.empty() ? "" : "\n", name);
  }
  void Number(std::string_view key, double v) { text_ += fmt::format("{} = {}\n", key, Float(v)); }
  void Integer(std::string_view key, long long v) { text_ += fmt::format("{} = {}\n", key, v); }
  void String(std::string_view key, std::string_view v) {
    text_ += fmt::format("{} = \"{}\"\n", key, v);  // kinds and names: no character to escape
  }
  void Boolean(std::string_view key, bool v) {
    text_ += fmt::format("{} = {}\n", key, v ? "true" : "false");
  }
  void Numbers(std::string_view key, const std::vector<double>& v) {
    std::string items;
    for (double x : v) items += (items.empty() ? "" : ", ") + Float(x);
    text_ += fmt::format("{} = [{}]\n", key, items);
  }
  const std::string& text() const { return text_; }

 private:
  std::string text_;
};

template <class P>
void WriteParameters(TomlWriter& w, std::span<const BasicParameterInfo<P>> table, const P& p) {
  for (const auto& info : table) w.Number(info.key, p.*info.member);
}

void WritePlant(TomlWriter& w, const Scenario& s) {
  w.Table("plant");
  if (const PlantParameters* p = s.paper_plant()) {
    w.String("kind", "load_pressure");
    WriteParameters(w, ParameterTable(), *p);
    return;
  }
  const auto& two = std::get<TwoChamberOptions>(s.plant);
  w.String("kind", "two_chamber");
  WriteParameters(w, TwoChamberParameterTable(), two.parameters);
  const ExternalForce& f = two.external_force;
  w.Table("external_force");
  switch (f.kind) {
    case ExternalForceKind::kNone:
      w.String("kind", "none");
      break;
    case ExternalForceKind::kConstant:
      w.String("kind", "constant");
      w.Number(kExternalForceKey, f.force_n);
      break;
    case ExternalForceKind::kTable:
      w.String("kind", "table");
      w.Numbers(kExternalTimesKey, f.times_s);
      w.Numbers(kExternalForcesKey, f.forces_n);
      break;
    case ExternalForceKind::kWorkpiece:
      w.String("kind", "workpiece");
      w.Number(kWorkpiecePositionKey, f.workpiece_position_m);
      w.Number(kWorkpieceStiffnessKey, f.workpiece_stiffness_n_per_m);
      w.Number(kWorkpieceDampingKey, f.workpiece_damping_n_s_per_m2);
      break;
  }
}

void WriteSensors(TomlWriter& w, const Scenario& s) {
  // The reader refuses a sensor table the controller does not read.
  if (!s.reads_position_sensor()) return;
  w.Table("sensor");
  w.Number("supply_voltage_v", s.sensor.supply_voltage_v);
  w.Integer("adc_bits", s.sensor.adc_bits);
  w.Number("noise_std_v", s.sensor.noise_std_v);
  w.Integer("seed", static_cast<long long>(s.sensor.seed));
  // Only the press cycle reads the transducers, and the reader refuses the table for another.
  if (!std::holds_alternative<PressCycleOptions>(s.controller)) return;
  const PressureTransducerOptions& p = s.pressure_sensors;
  w.Table("pressure_sensors");
  w.Number("min_pressure_pa", p.min_pressure_pa);
  if (p.max_pressure_pa) w.Number("max_pressure_pa", *p.max_pressure_pa);
  w.Integer("adc_bits", p.adc_bits);
  w.Number("noise_std_pa", p.noise_std_pa);
  w.Integer("seed", static_cast<long long>(p.seed));
}

std::string ToString(AntiWindup a) {
  switch (a) {
    case AntiWindup::kNone:
      return "none";
    case AntiWindup::kClamping:
      return "clamping";
    case AntiWindup::kBackCalculation:
      return "back_calculation";
  }
  return "?";
}

// The keys ReadLaw reads for the law's kind.
void WriteLaw(TomlWriter& w, const LawOptions& o) {
  w.Number("output_limit_v", o.output_limit_v);
  w.Number("velocity_feedforward_v_s_per_m", o.velocity_feedforward_v_s_per_m);
  w.Number("acceleration_feedforward_v_s2_per_m", o.acceleration_feedforward_v_s2_per_m);
  switch (o.kind) {
    case LawKind::kPid:
      w.Number("kp_v_per_m", o.kp_v_per_m);
      w.Number("ki_v_per_m_s", o.ki_v_per_m_s);
      w.Number("kd_v_s_per_m", o.kd_v_s_per_m);
      w.Number("tracking_time_s", o.tracking_time_s);
      w.String("anti_windup", ToString(o.anti_windup));
      break;
    case LawKind::kStateFeedback:
      w.Number("kx_v_per_m", o.kx_v_per_m);
      w.Number("kv_v_s_per_m", o.kv_v_s_per_m);
      w.Number("kpl_v_per_pa", o.kpl_v_per_pa);
      break;
    case LawKind::kSlidingMode:
      w.Number("lambda_per_s", o.lambda_per_s);
      w.Number("switching_gain_v", o.switching_gain_v);
      w.Number("boundary_layer_m_s", o.boundary_layer_m_s);
      w.Number("velocity_gain_m_s_per_v", o.velocity_gain_m_s_per_v);
      break;
    case LawKind::kFeedbackLinearization:
      w.Number("linearization_gain_per_s", o.linearization_gain_per_s);
      break;
  }
}

void WriteTiming(TomlWriter& w, const SampleTiming& t) {
  w.Number("sample_period_s", t.sample_period_s);
  w.Integer("delay_samples", t.delay_samples);
  w.Integer("dac_bits", t.dac_bits);
  w.Number("derivative_filter_time_constant_s", t.derivative_filter_time_constant_s);
}

void WriteFirmwareTarget(TomlWriter& w, FirmwareTarget target, const std::string& elf) {
  w.String("target", ToString(target));
  if (!elf.empty()) w.String("firmware_elf", elf);
}

void WriteController(TomlWriter& w, const ControllerOptions& controller) {
  w.Table("controller");
  std::visit(Overloaded{[&w](const MicrocontrollerPdOptions& m) {
                          w.String("kind", "pd_microcontroller");
                          w.Number("kp_v_per_m", m.kp_v_per_m);
                          w.Number("kd_v_s_per_m", m.kd_v_s_per_m);
                          w.Number("output_limit_v", m.output_limit_v);
                          WriteTiming(w, m);
                          w.Boolean("firmware", m.firmware);
                          WriteFirmwareTarget(w, m.firmware_target, m.firmware_elf);
                        },
                        [&w](const ContinuousPdOptions& c) {
                          w.String("kind", "pd_continuous");
                          w.Number("kp_v_per_m", c.kp_v_per_m);
                          w.Number("kd_v_s_per_m", c.kd_v_s_per_m);
                          w.Number("output_limit_v", c.output_limit_v);
                        },
                        [&w](const OpenLoopOptions&) { w.String("kind", "open_loop"); },
                        [&w](const MicrocontrollerLawOptions& l) {
                          w.String("kind", ToString(l.law.kind) + "_microcontroller");
                          WriteLaw(w, l.law);
                          WriteTiming(w, l);
                          w.Integer("pressure_adc_bits", l.pressure_adc_bits);
                          w.Boolean("firmware", l.firmware);
                          WriteFirmwareTarget(w, l.firmware_target, l.firmware_elf);
                        },
                        [&w](const ContinuousLawOptions& cl) {
                          w.String("kind", ToString(cl.law.kind) + "_continuous");
                          WriteLaw(w, cl.law);
                        },
                        [&w](const PressCycleOptions& p) {
                          w.String("kind", "press_cycle");
                          WriteTiming(w, p);
                          w.Number("output_limit_v", p.output_limit_v);
                          w.Number("kp_v_per_m", p.kp_v_per_m);
                          w.Number("ki_v_per_m_s", p.ki_v_per_m_s);
                          w.Number("kd_v_s_per_m", p.kd_v_s_per_m);
                          w.Number("force_kp_v_per_n", p.force_kp_v_per_n);
                          w.Number("force_ki_v_per_n_s", p.force_ki_v_per_n_s);
                          w.Number("press_force_n", p.press_force_n);
                          w.Number("contact_force_n", p.contact_force_n);
                          w.Number("press_position_m", p.press_position_m);
                          w.Number("dwell_s", p.dwell_s);
                          w.Number("dwell_band_n", p.dwell_band_n);
                          w.Number("return_position_m", p.return_position_m);
                          w.Number("return_speed_m_s", p.return_speed_m_s);
                        }},
             controller);
}

// `unit`: "m" for the position reference, "v" for the open-loop command.
void WriteReference(TomlWriter& w, const char* table, const Reference& r, const char* unit) {
  if (r.scale() != 1.0)
    throw std::invalid_argument(fmt::format(
        "[{}]: a reference scaled by {:g} has no scenario file form", table, r.scale()));
  const auto key = [&](const char* name) { return fmt::format("{}_{}", name, unit); };
  w.Table(table);
  if (const auto* s = std::get_if<StepShape>(&r.shape())) {
    w.String("kind", "step");
    w.Number(key("initial"), s->initial);
    w.Number(key("final"), s->final);
    w.Number("time_s", s->time_s);
  } else if (const auto* s = std::get_if<RampShape>(&r.shape())) {
    w.String("kind", "ramp");
    w.Number(key("initial"), s->initial);
    w.Number(fmt::format("rate_{}_per_s", unit), s->rate_per_s);
    w.Number("start_s", s->start_s);
    w.Number(key("final"), s->final);
  } else if (const auto* s = std::get_if<SineShape>(&r.shape())) {
    w.String("kind", "sine");
    w.Number(key("offset"), s->offset);
    w.Number(key("amplitude"), s->amplitude);
    w.Number("frequency_hz", s->frequency_hz);
    w.Number("start_s", s->start_s);
  } else if (const auto* s = std::get_if<PressStrokeShape>(&r.shape());
             s != nullptr && std::string_view(unit) == "m") {
    w.String("kind", "press_stroke");
    w.Number("start_m", s->start);
    w.Number("rest_s", s->rest_s);
    w.Number("approach_distance_m", s->approach_distance);
    w.Number("approach_speed_m_s", s->approach_speed_per_s);
    w.Number("press_distance_m", s->press_distance);
    w.Number("press_speed_m_s", s->press_speed_per_s);
    w.Number("dwell_s", s->dwell_s);
    w.Number("return_speed_m_s", s->return_speed_per_s);
    w.Number("acceleration_m_s2", s->acceleration_per_s2);
  } else {
    throw std::invalid_argument(
        fmt::format("[{}]: a multisine, chirp or (for a command) press stroke has no scenario "
                    "file form; a file takes step, ramp or sine{}",
                    table, std::string_view(unit) == "m" ? " or press_stroke" : ""));
  }
}

void WriteRun(TomlWriter& w, const Scenario& s) {
  if (!s.initial_state.entries.empty()) {
    w.Table("initial");
    for (const auto& [name, value] : s.initial_state.entries) w.Number(name, value);
  }
  w.Table("simulation");
  w.Number("duration_s", s.duration_s);
  w.Number("output_step_s", s.output_step_s);
  const SolverOptions& o = s.solver;
  if (o.absolute_tolerance_scale != 1.0)
    throw std::invalid_argument(fmt::format(
        "[solver]: absolute_tolerance_scale = {:g} has no scenario file form (scale each atol_ "
        "instead)",
        o.absolute_tolerance_scale));
  w.Table("solver");
  w.String("method", ToString(o.method));
  w.Number("relative_tolerance", o.relative_tolerance);
  for (const auto& [name, value] : o.absolute_tolerance.entries) w.Number("atol_" + name, value);
  w.Number("fixed_step_s", o.fixed_step_s);
  w.Number("initial_step_s", o.initial_step_s);
  w.Number("min_step_s", o.min_step_s);
  w.Integer("max_steps", o.max_steps);
}

}  // namespace

std::string ScenarioToToml(const Scenario& s) {
  TomlWriter w;
  WritePlant(w, s);
  WriteSensors(w, s);
  WriteController(w, s.controller);
  // An open loop's run still logs the position reference next to its command.
  WriteReference(w, "reference", s.reference, "m");
  if (const auto* open = std::get_if<OpenLoopOptions>(&s.controller))
    WriteReference(w, "command", open->command_v, "v");
  WriteRun(w, s);
  return w.text();
}

}  // namespace hydroservo
