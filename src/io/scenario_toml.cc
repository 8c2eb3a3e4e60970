#include "io/scenario_toml.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "model/overloaded.h"
#include "simulation/controller_descriptors.h"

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
  /// One table of an array of tables, `[[name]]`.
  void ArrayTable(std::string_view name) {
    text_ += fmt::format("{}[[{}]]\n", text_.empty() ? "" : "\n", name);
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

// One term: the `[external_force]` table alone, or one `[[external_force]]` of several.
void WriteExternalForce(TomlWriter& w, const ExternalForce& f, bool one_of_several) {
  if (one_of_several) {
    w.ArrayTable("external_force");
  } else {
    w.Table("external_force");
  }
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

// The catalog keys of c that still give p's values (a sweep or an override may have changed
// them since), as K::CatalogKeys lists them: those that, applied as the reader does over the
// model keys written for the others, give p's members back. Dropping one changes what the
// others apply over (a changed cap area with a rod diameter given), hence the loop.
template <class K>
std::vector<CatalogKey> CatalogKeysHeld(CatalogInputs c, const typename K::Parameters& p) {
  const std::vector<CatalogKey> keys = K::CatalogKeys();
  for (bool dropped = true; dropped;) {
    dropped = false;
    typename K::Parameters applied = p;
    K::ApplyCatalog(c, applied);
    for (const CatalogKey& k : keys)
      for (const auto& info : K::Table())
        if (c.*k.member && info.key == k.replaces && applied.*info.member != p.*info.member)
          c.*k.member = std::nullopt, dropped = true;
  }
  std::vector<CatalogKey> held;
  for (const CatalogKey& k : keys)
    if (c.*k.member) held.push_back(k);
  return held;
}

// Each model key, or the catalog keys the file gave for it when they still give its value.
void WritePlant(TomlWriter& w, const Scenario& s) {
  w.Table("plant");
  VisitPlantKind(s.plant, [&](auto kind, const auto& o) {
    using K = decltype(kind);
    w.String("kind", K::kName);
    const auto& p = K::ParametersOf(o);
    const std::vector<CatalogKey> held = CatalogKeysHeld<K>(s.plant_catalog, p);
    const auto given = [&held](std::string_view key) {
      return std::any_of(held.begin(), held.end(),
                         [&](const CatalogKey& k) { return k.key == key; });
    };
    for (const auto& info : K::Table()) {
      bool replaced = false;
      for (const CatalogKey& k : held) replaced = replaced || k.replaces == info.key;
      if (!replaced) w.Number(info.key, p.*info.member);
    }
    // A qualifier only with the key it qualifies.
    for (const CatalogKey& k : held)
      if (k.needs.empty() || given(k.needs)) w.Number(k.key, *(s.plant_catalog.*k.member));
    if constexpr (TakesExternalForce<typename K::Options>)
      for (const ExternalForce& f : o.external_force.terms)
        WriteExternalForce(w, f, o.external_force.terms.size() > 1);
  });
}

// Only a pump: a constant supply's files keep their text. Only the keys set: a default that
// follows the plant (the cracking pressure its P_s) still follows it when read back.
void WriteSupply(TomlWriter& w, const SupplyOptions& supply) {
  if (supply.kind == SupplyKind::kConstant) return;
  w.Table("supply");
  w.String("kind", ToString(supply.kind));
  for (const SupplyParameterInfo& info : SupplyParameterTable())
    if (const double v = supply.pump.*info.member; !std::isnan(v)) w.Number(info.key, v);
  if (const auto& c = supply.pump.compensator)
    for (const CompensatorParameterInfo& info : CompensatorParameterTable())
      if (const double v = (*c).*info.member; !std::isnan(v)) w.Number(info.key, v);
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

// Each row of a controller key table, as the reader reads it back.
template <class O>
void WriteKeys(TomlWriter& w, std::span<const ControllerKey<O>> keys, const O& o) {
  for (const auto& k : keys)
    std::visit(Overloaded{[&](double O::*m) { w.Number(k.key, o.*m); },
                          [&](int O::*m) { w.Integer(k.key, o.*m); },
                          [&](bool O::*m) { w.Boolean(k.key, o.*m); }},
               k.member);
}

// The kind, then its descriptor's keys in its order; a name key only when set.
void WriteController(TomlWriter& w, const ControllerOptions& controller) {
  w.Table("controller");
  std::visit(
      [&w](const auto& o) {
        using D = DescriptorOf<decltype(o)>;
        w.String("kind", D::Name(o));
        D::ForEachKey(
            o, Overloaded{[&w](const auto& keys, const auto& part) { WriteKeys(w, keys, part); },
                          [&w](const TextKey& k, const std::string& value) {
                            if (!value.empty()) w.String(k.key, value);
                          }});
      },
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
  // Only when raised or lowered: the files written before the key keep their text.
  if (s.max_output_bytes != kDefaultMaxOutputBytes)
    w.Number("max_output_bytes", s.max_output_bytes);
  if (s.max_samples != kDefaultMaxSamples) w.Number("max_samples", s.max_samples);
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
  WriteSupply(w, s.supply);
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
