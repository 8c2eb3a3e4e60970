#include "io/scenario_file.h"

#include <cctype>
#include <cmath>
#include <filesystem>
#include <vector>

#include <fmt/format.h>

#include "control/firmware_gains.h"
#include "io/plant_file.h"
#include "io/supply_file.h"
#include "io/whole_file.h"
#include "mcu/avr_target.h"
#include "model/overloaded.h"
#include "model/supplied_plant.h"
#include "simulation/components.h"
#include "simulation/controller_descriptors.h"

namespace hydroservo {
namespace {

// "two_chamber": the kinds whose options carry an external force.
std::string KindsTakingExternalForce() {
  std::string out;
  ForEachPlantKind([&out](auto kind) {
    using K = decltype(kind);
    if constexpr (TakesExternalForce<typename K::Options>)
      out += fmt::format("{}{}", out.empty() ? "" : ", ", K::kName);
  });
  return out;
}

// Reads a reference table whose values carry `unit` ("m" for a position, "v" for a command).
Reference ReadReference(TomlTableReader& t, const std::string& unit) {
  const std::string kind = t.String("kind", "step");
  const auto key = [&](const char* name) { return fmt::format("{}_{}", name, unit); };
  if (kind == "step") {
    StepShape s{0.0, unit == "m" ? 0.039 : 0.0, 0.0};
    s.initial = t.Number(key("initial"), s.initial);
    s.final = t.Number(key("final"), s.final);
    s.time_s = t.Number("time_s", s.time_s);
    return Reference::Step(s);
  }
  if (kind == "ramp") {
    RampShape s;
    s.initial = t.Number(key("initial"), s.initial);
    s.rate_per_s = t.Number(fmt::format("rate_{}_per_s", unit), s.rate_per_s);
    s.start_s = t.Number("start_s", s.start_s);
    s.final = t.Number(key("final"), s.final);
    return Reference::Ramp(s);
  }
  if (kind == "sine") {
    SineShape s;
    s.offset = t.Number(key("offset"), s.offset);
    s.amplitude = t.Number(key("amplitude"), s.amplitude);
    s.frequency_hz = t.Positive("frequency_hz", s.frequency_hz);
    s.start_s = t.Number("start_s", s.start_s);
    return Reference::Sine(s);
  }
  if (kind == "press_stroke" && unit == "m") {
    PressStrokeShape s;
    s.start = t.Number("start_m", s.start);
    s.rest_s = t.NonNegative("rest_s", s.rest_s);
    s.approach_distance = t.NonNegative("approach_distance_m", s.approach_distance);
    s.approach_speed_per_s = t.Positive("approach_speed_m_s", s.approach_speed_per_s);
    s.press_distance = t.NonNegative("press_distance_m", s.press_distance);
    s.press_speed_per_s = t.Positive("press_speed_m_s", s.press_speed_per_s);
    s.dwell_s = t.NonNegative("dwell_s", s.dwell_s);
    s.return_speed_per_s = t.Positive("return_speed_m_s", s.return_speed_per_s);
    s.acceleration_per_s2 = t.Positive("acceleration_m_s2", s.acceleration_per_s2);
    return Reference::PressStroke(s);
  }
  t.Fail("kind", fmt::format("= \"{}\" is not allowed; allowed: {}", kind,
                             unit == "m" ? "step, ramp, sine, press_stroke" : "step, ramp, sine"));
}

// Each row of a controller key table, by its rule; the value in `o` is the default. GCC 12 at -O3
// takes the visit's int and bool branches, never taken for a struct of doubles, for reads of its
// padding ("may be used uninitialized"), as in ControllerKey::Value.
#if !defined(__clang__)  // clang (the fuzzers' compiler) has no such warning
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
template <class O>
void ReadKeys(TomlTableReader& t, std::span<const ControllerKey<O>> keys, O& o) {
  const auto number = [&t](const ControllerKey<O>& k, double fallback) {
    switch (k.rule) {
      case KeyRule::kPositive:
        return t.Positive(k.key, fallback);
      case KeyRule::kNonNegative:
        return t.NonNegative(k.key, fallback);
      default:
        return t.Number(k.key, fallback);
    }
  };
  for (const auto& k : keys)
    std::visit(Overloaded{[&](double O::*m) { o.*m = number(k, o.*m); },
                          [&](int O::*m) {
                            o.*m = static_cast<int>(t.Integer(k.key, o.*m, k.min, k.max));
                          },
                          [&](bool O::*m) { o.*m = t.Boolean(k.key, o.*m); }},
               k.member);
}
#if !defined(__clang__)
#pragma GCC diagnostic pop
#endif

// The law's own keys; the defaults are DesignLaw's for the paper's plant, LawOptions' own for
// another (whose design would need its own linearization: give the gains).
LawOptions ReadLaw(TomlTableReader& t, LawKind kind, const PlantParameters* paper) {
  LawOptions o = paper ? DesignLaw(kind, *paper) : LawOptions{};
  o.kind = kind;
  // Gains whose default is a design on the paper's linearized plant: another plant must give them,
  // or the law would run on zeros (a state feedback that never moves the piston).
  if (!paper) {
    std::vector<const char*> designed;
    if (kind == LawKind::kStateFeedback) designed = {"kx_v_per_m", "kv_v_s_per_m", "kpl_v_per_pa"};
    if (kind == LawKind::kSlidingMode) designed = {"velocity_gain_m_s_per_v"};
    for (const char* key : designed)
      if (!t.Has(key))
        t.Fail("kind", fmt::format("{}: give {}; its default is designed for the paper's plant "
                                   "([plant] kind = \"load_pressure\") alone",
                                   ToString(kind), key));
  }
  ReadKeys(t, LawKeys(kind), o);
  if (kind == LawKind::kPid) {
    const std::string aw = t.String("anti_windup", "clamping");
    if (aw == "none") {
      o.anti_windup = AntiWindup::kNone;
    } else if (aw == "clamping") {
      o.anti_windup = AntiWindup::kClamping;
    } else if (aw == "back_calculation") {
      o.anti_windup = AntiWindup::kBackCalculation;
    } else {
      t.Fail("anti_windup", fmt::format("= \"{}\" is not allowed; allowed: none, clamping, "
                                        "back_calculation",
                                        aw));
    }
  }
  return o;
}

void ReadSampleTiming(TomlTableReader& t, SampleTiming& o) { ReadKeys(t, SampleTimingKeys(), o); }

// `kind = "press_cycle"`: the positions must lie inside the plant's stroke.
PressCycleOptions ReadPressCycle(TomlTableReader& t, double half_stroke_m) {
  PressCycleOptions o;
  ReadSampleTiming(t, o);
  ReadKeys(t, PressCycleKeys(), o);
  if (!(o.contact_force_n < o.press_force_n))
    t.Fail("contact_force_n",
           fmt::format("= {:g} must be below press_force_n = {:g}: the press starts on the way up "
                       "to the setpoint",
                       o.contact_force_n, o.press_force_n));
  for (const char* key : {"press_position_m", "return_position_m"}) {
    const double v =
        key == std::string_view("press_position_m") ? o.press_position_m : o.return_position_m;
    if (!(std::abs(v) < half_stroke_m))
      t.Fail(key, fmt::format("= {0:g} must lie inside the stroke (-{1:g}, {1:g}) m (plant "
                              "half_stroke_m = {1:g})",
                              v, half_stroke_m));
  }
  try {
    o.Validate();
  } catch (const std::invalid_argument& e) {
    t.Fail("kind", e.what());
  }
  return o;
}

// `[pressure_sensors]`: one transducer model for the cap and rod chambers; its full scale is the
// supply pressure unless max_pressure_pa sets it.
PressureTransducerOptions ReadPressureSensors(TomlTableReader& t, double supply_pressure_pa) {
  PressureTransducerOptions o;
  o.min_pressure_pa = t.Number("min_pressure_pa", o.min_pressure_pa);
  if (t.Has("max_pressure_pa")) o.max_pressure_pa = t.Number("max_pressure_pa", 0.0);
  const double max_pa = o.max_pressure_pa.value_or(supply_pressure_pa);
  if (!(max_pa > o.min_pressure_pa)) {
    if (o.max_pressure_pa)
      t.Fail("max_pressure_pa",
             fmt::format("= {:g} must be above min_pressure_pa = {:g}", max_pa, o.min_pressure_pa));
    t.Fail("min_pressure_pa",
           fmt::format("= {:g} must be below the full scale, the plant's supply_pressure_pa = {:g} "
                       "as max_pressure_pa is unset",
                       o.min_pressure_pa, max_pa));
  }
  o.adc_bits = static_cast<int>(t.Integer("adc_bits", o.adc_bits, 0, 24));
  o.noise_std_pa = t.NonNegative("noise_std_pa", o.noise_std_pa);
  o.seed = static_cast<std::uint64_t>(
      t.Integer("seed", static_cast<std::int64_t>(o.seed), 0, INT64_MAX));
  return o;
}

// With firmware = true, each gain must fit the firmware's fixed-point format: a gain that does
// not is refused at its own key, in the key's unit.
void CheckFirmwareGains(TomlTableReader& t, const MicrocontrollerLawOptions& o,
                        const PotentiometerOptions& sensor, double half_stroke_m) {
  if (!o.firmware) return;
  // The PWM's width is the controller's own key: refused there, not at `firmware`.
  if (o.dac_bits > 11 && t.Has("dac_bits"))
    t.Fail("dac_bits", fmt::format("= {} with firmware = true: the firmware's PWM output takes at "
                                   "most 11 bits (2047 counts, firmware/hs_pid.h); set dac_bits "
                                   "<= 11 or firmware = false",
                                   o.dac_bits));
  try {
    FirmwareGainsFor(o, sensor, half_stroke_m);
  } catch (const FirmwareGainError& e) {
    t.Fail(e.key(), e.what());
  } catch (const std::invalid_argument& e) {
    t.Fail("firmware", e.what());
  }
}

// `target` and `firmware_elf`: where the firmware runs (firmware = true). The ATmega328P needs its
// ELF (a relative path is the scenario file's folder's), its 10-bit ADC and a sample period its
// timer makes exactly.
void ReadFirmwareTarget(TomlTableReader& t, bool firmware, double sample_period_s,
                        const PotentiometerOptions& sensor, const std::string& file,
                        FirmwareTarget& target, std::string& elf) {
  const std::string name = t.String("target", "host");
  if (name == "host") {
    target = FirmwareTarget::kHost;
  } else if (name == "atmega328p") {
    target = FirmwareTarget::kAtmega328p;
  } else {
    t.Fail("target", fmt::format("= \"{}\" is not allowed; allowed: host (software in the loop), "
                                 "atmega328p (its ELF on simavr: processor in the loop)",
                                 name));
  }
  if (target == FirmwareTarget::kHost) {
    if (t.Has("firmware_elf"))
      t.Fail("firmware_elf", "is the ATmega328P's firmware: it needs target = \"atmega328p\"");
    return;
  }
  if (!firmware)
    t.Fail("target",
           "= \"atmega328p\" runs the firmware on the emulated ATmega328P: it needs firmware = "
           "true in [controller]");
  if (sensor.adc_bits != 10)
    t.Fail("target", fmt::format("= \"atmega328p\": the ATmega328P's ADC has 10 bits, [sensor] "
                                 "adc_bits = {}; set adc_bits = 10 or target = \"host\"",
                                 sensor.adc_bits));
  const bool given = t.Has("firmware_elf");
  if (given) {
    std::filesystem::path p(t.String("firmware_elf", ""));
    if (p.is_relative()) p = std::filesystem::path(file).parent_path() / p;
    elf = p.string();
  }
  const std::string path = given ? elf : DefaultAvrFirmwarePath();
  AvrFirmwareInfo info{};
  try {
    info = ReadAvrFirmwareInfo(path);
  } catch (const std::invalid_argument& e) {
    t.Fail(given ? "firmware_elf" : "target",
           fmt::format("{}: {}", e.what(),
                       given ? "give the ELF avr-gcc built for the ATmega328P"
                             : "build it (cmake --build BUILD --target hydroservo_avr_firmware) "
                               "or give its path in [controller] firmware_elf"));
  }
  if (info.mcu != "atmega328p")
    t.Fail(given ? "firmware_elf" : "target",
           fmt::format("{} is built for the {}; target = \"atmega328p\" needs an ELF for the "
                       "atmega328p",
                       path, info.mcu));
  const double cycles = sample_period_s * info.clock_hz;
  const double whole = std::round(cycles);
  if (std::abs(cycles - whole) > 1e-6 * cycles ||
      !AvrSampleTimerFor(static_cast<std::int64_t>(whole)))
    t.Fail("sample_period_s",
           fmt::format("= {:g} s is {:g} cycles at the ATmega328P's {:g} MHz; its timer 2 makes "
                       "prescaler (1, 8, 32, 64, 128, 256 or 1024) x 1..256 cycles exactly, so "
                       "choose such a period (1e-3 s: 64 x 250)",
                       sample_period_s, cycles, info.clock_hz * 1e-6));
}

// What a kind's reader checks its keys against.
struct ControllerReadContext {
  const PlantParameters* paper;  ///< null for another plant kind
  const PlantRanges& ranges;
  const PotentiometerOptions& sensor;
  const std::string& file;
};

// A kind of key tables alone: each read by its rule, the kind's default otherwise. A kind with a
// name key (anti_windup, target) or a check across keys has its own ReadKind below.
template <class O>
O ReadKind(TomlTableReader& t, O o, const ControllerReadContext&) {
  DescriptorOf<O>::ForEachKey(o, [&t](const auto& keys, auto& part) { ReadKeys(t, keys, part); });
  return o;
}

PressCycleOptions ReadKind(TomlTableReader& t, const PressCycleOptions&,
                           const ControllerReadContext& c) {
  return ReadPressCycle(t, c.ranges.half_stroke_m);
}

MicrocontrollerLawOptions ReadKind(TomlTableReader& t, const MicrocontrollerLawOptions& named,
                                   const ControllerReadContext& c) {
  MicrocontrollerLawOptions o;
  o.law = ReadLaw(t, named.law.kind, c.paper);
  ReadSampleTiming(t, o);
  ReadKeys(t, MicrocontrollerLawKeys(), o);
  ReadKeys(t, FirmwareKeys<MicrocontrollerLawOptions>(), o);
  // What the firmware cannot run is refused at the key to change, or at firmware = true
  // when the value is the reader's design (the PID's velocity feedforward).
  if (const auto obstacle = o.firmware ? FindFirmwareObstacle(o) : std::nullopt) {
    if (t.Has(obstacle->key)) t.Fail(obstacle->key, obstacle->Message(false));
    t.Fail("firmware", "= true, but " + obstacle->Message(true));
  }
  ReadFirmwareTarget(t, o.firmware, o.sample_period_s, c.sensor, c.file, o.firmware_target,
                     o.firmware_elf);
  try {
    o.Validate();
  } catch (const std::invalid_argument& e) {
    t.Fail("kind", e.what());
  }
  CheckFirmwareGains(t, o, c.sensor, c.ranges.half_stroke_m);
  return o;
}

ContinuousLawOptions ReadKind(TomlTableReader& t, const ContinuousLawOptions& named,
                              const ControllerReadContext& c) {
  ContinuousLawOptions o{ReadLaw(t, named.law.kind, c.paper)};
  try {
    o.Validate();
  } catch (const std::invalid_argument& e) {
    t.Fail("kind", e.what());
  }
  return o;
}

MicrocontrollerPdOptions ReadKind(TomlTableReader& t, const MicrocontrollerPdOptions&,
                                  const ControllerReadContext& c) {
  MicrocontrollerPdOptions o;
  ReadKeys(t, PdKeys<MicrocontrollerPdOptions>(), o);
  ReadSampleTiming(t, o);
  ReadKeys(t, FirmwareKeys<MicrocontrollerPdOptions>(), o);
  ReadFirmwareTarget(t, o.firmware, o.sample_period_s, c.sensor, c.file, o.firmware_target,
                     o.firmware_elf);
  CheckFirmwareGains(t, AsLaw(o), c.sensor, c.ranges.half_stroke_m);
  return o;
}

ControllerOptions ReadController(TomlTableReader& t, const ControllerReadContext& c) {
  const std::string kind = t.String("kind", "pd_microcontroller");
  if ((t.Has("target") || t.Has("firmware_elf")) && kind != "pd_microcontroller" &&
      kind.find("_microcontroller") == std::string::npos)
    t.Fail(t.Has("target") ? "target" : "firmware_elf",
           fmt::format("chooses where the firmware runs (firmware = true): kind = \"{}\" has no "
                       "firmware; it runs pd_microcontroller, or pid_microcontroller without "
                       "feedforward",
                       kind));
  const std::optional<ControllerOptions> named = ControllerNamed(kind);
  if (!named)
    t.Fail("kind", fmt::format("= \"{}\" is not allowed; allowed: pd_microcontroller, "
                               "pd_continuous, open_loop, press_cycle, and pid, state_feedback, "
                               "sliding_mode or feedback_linearization with _microcontroller or "
                               "_continuous",
                               kind));
  return std::visit([&](const auto& o) -> ControllerOptions { return ReadKind(t, o, c); }, *named);
}

// The first key of table t that a component's message names as "KEY = VALUE ..." ("press_force_n
// = 60000 N must be below the cylinder's stall force"), for the line to point at; "kind" when it
// names none the file sets.
std::string KeyNamedIn(const TomlTableReader& t, const std::string& message) {
  for (std::size_t at = message.find(" ="); at != std::string::npos;
       at = message.find(" =", at + 2)) {
    std::size_t begin = at;
    while (begin > 0 && (std::islower(static_cast<unsigned char>(message[begin - 1])) ||
                         std::isdigit(static_cast<unsigned char>(message[begin - 1])) ||
                         message[begin - 1] == '_'))
      --begin;
    const std::string key = message.substr(begin, at - begin);
    if (!key.empty() && t.Has(key)) return key;
  }
  return "kind";
}

// An initial state the plant cannot start from (beyond the stroke or the spool's stops), refused
// at the key it names rather than when the run starts.
void RequireValidInitialState(const Scenario& s, const Plant& plant, const TomlTableReader& initial,
                              const std::string& file) {
  const std::vector<StateInfo> states(plant.states().begin(), plant.states().end());
  try {
    plant.ValidateInitialState(InitialState(s, plant, states));
  } catch (const std::invalid_argument& e) {
    const std::string message = e.what();
    for (const StateInfo& state : states)
      if (initial.Has(state.name) &&
          message.find(std::string(state.name) + " =") != std::string::npos)
        initial.Fail(state.name, message);
    throw ScenarioError(fmt::format("{}: {}", file, message));
  }
}

void ReadSolver(TomlTableReader& t, const std::vector<StateInfo>& states, SolverOptions& o) {
  const std::string method = t.String("method", ToString(o.method));
  if (method == "dopri5") {
    o.method = SolverMethod::kDopri5;
  } else if (method == "rk4") {
    o.method = SolverMethod::kRk4;
  } else if (method == "bdf") {
    o.method = SolverMethod::kBdf;
  } else if (method == "rosenbrock") {
    o.method = SolverMethod::kRosenbrock;
  } else if (method == "auto") {
    o.method = SolverMethod::kAuto;
  } else {
    t.Fail("method",
           fmt::format("= \"{}\" is not allowed; allowed: auto, dopri5, rosenbrock, bdf, rk4",
                       method));
  }
  o.relative_tolerance = t.Positive("relative_tolerance", o.relative_tolerance);
  // One absolute tolerance per state of this run's plant and controller, by name.
  for (const StateInfo& state : states) {
    const std::string key = "atol_" + std::string(state.name);
    if (t.Has(key)) {
      o.absolute_tolerance.Set(state.name, t.Positive(key, state.default_absolute_tolerance));
    } else {
      t.Accept(key);
    }
  }
  o.fixed_step_s = t.Positive("fixed_step_s", o.fixed_step_s);
  o.initial_step_s = t.Positive("initial_step_s", o.initial_step_s);
  o.min_step_s = t.Positive("min_step_s", o.min_step_s);
  o.max_steps = t.Integer("max_steps", o.max_steps, 1, 1'000'000'000'000);
}

}  // namespace

Scenario ParseScenario(std::string_view text, const std::string& file) {
  return ScenarioFromTable(ParseToml(text, file), file);
}

Scenario ScenarioFromTable(const toml::table& doc, const std::string& file) {
  TomlTableReader top(doc, file, "");
  Scenario s = DefaultScenario();
  if (auto plant = top.Table("plant")) s.plant = ReadPlant(*plant, s.plant_catalog);
  // One `[external_force]` table, or several `[[external_force]]`, summed.
  if (auto forces = top.Tables("external_force")) {
    VisitPlantKind(s.plant, [&](auto kind, auto& o) {
      using K = decltype(kind);
      if constexpr (TakesExternalForce<typename K::Options>) {
        o.external_force.terms.clear();
        for (TomlTableReader& force : *forces)
          o.external_force.terms.push_back(
              ReadExternalForce(force, K::ParametersOf(o).half_stroke_m));
      } else
        top.Fail("external_force",
                 fmt::format("acts on the piston of a plant of kind {}; this [plant] is kind = "
                             "\"{}\" (its load is [plant] spring_stiffness_n_per_m)",
                             KindsTakingExternalForce(), K::kName));
    });
  }
  if (auto supply = top.Table("supply")) s.supply = ReadSupply(*supply, SupplyContextOf(s.plant));
  std::optional<TomlTableReader> sensor = top.Table("sensor");
  if (sensor) {
    s.sensor.supply_voltage_v = sensor->Positive("supply_voltage_v", s.sensor.supply_voltage_v);
    s.sensor.adc_bits = static_cast<int>(sensor->Integer("adc_bits", s.sensor.adc_bits, 0, 24));
    s.sensor.noise_std_v = sensor->NonNegative("noise_std_v", s.sensor.noise_std_v);
    s.sensor.seed = static_cast<std::uint64_t>(
        sensor->Integer("seed", static_cast<std::int64_t>(s.sensor.seed), 0, INT64_MAX));
    sensor->RejectUnknownKeys();
  }
  // The plant's stroke and supply bound the sensors' and the controller's positions and pressures.
  // Built once: for its parameters' check here, the states and the checks at the end.
  std::unique_ptr<Plant> plant;
  try {
    plant = MakePlant(s);
  } catch (const std::invalid_argument& e) {
    throw ScenarioError(fmt::format("{}: {}", file, e.what()));
  }
  const PlantRanges ranges = plant->ranges();
  std::optional<TomlTableReader> pressure = top.Table("pressure_sensors");
  if (pressure) {
    s.pressure_sensors = ReadPressureSensors(*pressure, ranges.supply_pressure_pa);
    pressure->RejectUnknownKeys();
  }
  std::optional<TomlTableReader> controller = top.Table("controller");
  if (controller) {
    s.controller = ReadController(*controller, {s.paper_plant(), ranges, s.sensor, file});
    controller->RejectUnknownKeys();
  }
  // A sensor or transducer model no controller reads would look modelled and change nothing.
  if (sensor && !s.reads_position_sensor())
    top.Fail("sensor",
             fmt::format("is the potentiometer a sampled controller reads through its ADC (the "
                         "_microcontroller kinds and press_cycle); [controller] kind = \"{}\" is "
                         "continuous or open loop and reads no sensor: remove the table or use a "
                         "_microcontroller kind",
                         doc["controller"]["kind"].value_or(std::string("?"))));
  if (pressure && !std::holds_alternative<PressCycleOptions>(s.controller))
    top.Fail("pressure_sensors",
             "is read by the press_cycle controller only; this scenario's controller reads no "
             "chamber pressure transducer (state feedback's load pressure has its own "
             "pressure_adc_bits in [controller]): remove the table or use kind = \"press_cycle\"");
  if (auto reference = top.Table("reference")) {
    s.reference = ReadReference(*reference, "m");
    reference->RejectUnknownKeys();
  }
  if (auto command = top.Table("command")) {
    if (s.closed_loop())
      top.Fail("command", "is the open-loop command: it needs [controller] kind = \"open_loop\"");
    std::get<OpenLoopOptions>(s.controller).command_v = ReadReference(*command, "v");
    command->RejectUnknownKeys();
  } else if (!s.closed_loop()) {
    controller->Fail("kind", "= \"open_loop\" needs a [command] table (the valve command in V)");
  }
  // The states are the components': the plant's, then the controller's.
  std::vector<StateInfo> states;
  try {
    states = IntegratedStates(*plant, MakeController(s, *plant));
  } catch (const std::invalid_argument& e) {
    // A controller this plant cannot run: at the key the message names, or at its kind.
    if (controller) controller->Fail(KeyNamedIn(*controller, e.what()), e.what());
    throw ScenarioError(fmt::format("{}: {}", file, e.what()));
  }
  if (auto initial = top.Table("initial")) {
    for (const StateInfo& state : states) {
      if (initial->Has(state.name)) {
        s.initial_state.Set(state.name, initial->Number(state.name, 0.0));
      } else {
        initial->Accept(state.name);
      }
    }
    initial->RejectUnknownKeys();
    RequireValidInitialState(s, *plant, *initial, file);
  }
  if (auto sim = top.Table("simulation")) {
    s.duration_s = sim->Positive("duration_s", s.duration_s);
    s.output_step_s = sim->Positive("output_step_s", s.output_step_s);
    s.max_output_bytes = sim->Positive("max_output_bytes", s.max_output_bytes);
    s.max_samples = sim->Positive("max_samples", s.max_samples);
    sim->RejectUnknownKeys();
  }
  if (auto solver = top.Table("solver")) {
    ReadSolver(*solver, states, s.solver);
    solver->RejectUnknownKeys();
  }
  top.RejectUnknownKeys();
  // Scenario::Validate's checks on the plant and the states above, not on new ones.
  try {
    s.ValidateOptions(*plant);
    CheckRunStart(s, *plant, states);
  } catch (const std::invalid_argument& e) {
    throw ScenarioError(fmt::format("{}: {}", file, e.what()));
  }
  return s;
}

std::string ReadScenarioText(const std::string& path) {
  if (std::filesystem::is_directory(path))
    throw ScenarioError(fmt::format("{}: is a folder, not a scenario file", path));
  std::string text;
  try {
    text = ReadWholeFile(path);
  } catch (const std::invalid_argument&) {
    throw ScenarioError(fmt::format("{}: cannot open the scenario file (does it exist?)", path));
  }
  // An empty file is more likely a mistake than a wish for the defaults, which need no file.
  if (ParseToml(text, path).empty())
    throw ScenarioError(fmt::format(
        "{}: the file holds no table or key; run without a scenario for the built-in default",
        path));
  return text;
}

Scenario LoadScenario(const std::string& path) {
  return ParseScenario(ReadScenarioText(path), path);
}

}  // namespace hydroservo
