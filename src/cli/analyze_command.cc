#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "cli/coefficients.h"
#include "cli/commands.h"
#include "cli/format.h"
#include "io/output_file.h"
#include "io/scenario_file.h"
#include "linear/frequency_response.h"
#include "linear/pole_placement.h"
#include "linear/routh.h"
#include "linear/sampled_loop.h"
#include "linear/time_response.h"
#include "model/derived.h"
#include "model/linearize.h"
#include "model/plant_linearization.h"
#include "simulation/components.h"

namespace hydroservo::cli {
namespace {

using Json = nlohmann::ordered_json;

struct AnalyzeOptions {
  std::string plant;
  std::string num, den;
  std::string linearize;
  std::optional<double> spool_position_m, load_pressure_pa;
  std::optional<double> position_m;
  double velocity_m_s = 0.0;
  std::string pd, pid, place;
  std::optional<double> sample_period_s;  ///< the controller sampled: the loop in z
  double delay_samples = 0.0;
  std::string bode;
  std::string bode_file = "bode.csv";
  std::string output = "position";  ///< of the linearization: a LinearOutput's name or "all"
  StepInfoOptions step;
  bool json = false;
};

// A transfer function of the linearization to one output.
struct OutputTransferFunction {
  LinearOutput output;
  TransferFunction g;
};

struct System {
  std::string name;
  TransferFunction g;
  Json operating_point = nullptr;  ///< of a general linearization: its states and command
  /// --output all: every output the plant has, position first; the loop is the position's.
  std::vector<OutputTransferFunction> outputs = {};
};

// The outputs of --output NAME (one) or all, among those the plant has (`has`).
template <typename Has>
std::vector<LinearOutput> ChosenOutputs(const AnalyzeOptions& o, std::string_view kind, Has has) {
  std::vector<LinearOutput> available;
  std::string allowed;
  for (const LinearOutput& out : LinearOutputs())
    if (has(out)) {
      available.push_back(out);
      allowed += std::string(out.name) + ", ";
    }
  if (o.output == "all") return available;
  for (const LinearOutput& out : available)
    if (out.name == o.output) return {out};
  throw std::invalid_argument(
      fmt::format("--output {}: the {} plant of {} has no such output; "
                  "allowed: {}all",
                  o.output, kind, o.linearize, allowed));
}

// The system of the outputs chosen: the loop on the only one, or on the position with all.
System WithOutputs(std::string name, Json operating_point,
                   std::vector<OutputTransferFunction> outputs) {
  const LinearOutput& first = outputs.front().output;
  System system{fmt::format("{} (command V to {} {})", name, first.what, first.unit),
                outputs.front().g, std::move(operating_point)};
  if (outputs.size() > 1) system.outputs = std::move(outputs);
  return system;
}

// The paper's plant linearizes analytically at the operating point given (eq. 10's form too);
// any other plant at the steady motion through --position-m at --velocity-m-s, from its
// automatic-differentiation Jacobian.
System LinearizeScenario(const AnalyzeOptions& o, std::optional<Linearization>& lin,
                         std::optional<PlantLinearization>& general) {
  if (!std::isfinite(o.velocity_m_s) || (o.position_m && !std::isfinite(*o.position_m)))
    throw std::invalid_argument("--velocity-m-s and --position-m must be finite numbers");
  const Scenario s = LoadScenario(o.linearize);
  if (const PlantParameters* paper = s.paper_plant()) {
    if (o.position_m)
      throw std::invalid_argument(fmt::format(
          "--position-m sets the two-chamber plant's operating point; the paper's plant of {} "
          "does not depend on the position and is linearized at --spool-position-m, "
          "--load-pressure-pa, --velocity-m-s",
          o.linearize));
    // A velocity beyond the valve's full opening is no operating point of this plant.
    const double speed_m_s = Derive(*paper).no_load_speed_m_s;
    if (!(std::abs(o.velocity_m_s) <= speed_m_s))
      throw std::invalid_argument(fmt::format(
          "--velocity-m-s {:g}: beyond the valve's no-load speed {:.4g} m/s (its full opening "
          "Q_max / A); no steady motion is that fast",
          o.velocity_m_s, speed_m_s));
    lin = Linearize(*paper, {o.spool_position_m.value_or(0.0), o.load_pressure_pa.value_or(0.0),
                             o.velocity_m_s});
    std::vector<OutputTransferFunction> outputs;
    for (const LinearOutput& out : ChosenOutputs(o, "load_pressure", [](const LinearOutput& out) {
           return out.name == "position" || out.name == "force" || out.name == "load_pressure";
         }))
      outputs.push_back({out, out.name == "position" ? lin->full
                              : out.name == "force"  ? lin->force
                                                     : lin->load_pressure});
    return WithOutputs("the linearized 5-state model of " + o.linearize, nullptr,
                       std::move(outputs));
  }
  const std::unique_ptr<Plant> plant = MakePlant(s);
  if (o.spool_position_m || o.load_pressure_pa)
    throw std::invalid_argument(fmt::format(
        "--spool-position-m and --load-pressure-pa set the paper's plant's operating point; the "
        "{} plant of {} is linearized at the steady motion --position-m, --velocity-m-s, whose "
        "spool position and pressures follow",
        plant->kind(), o.linearize));
  const std::vector<LinearOutput> chosen =
      ChosenOutputs(o, plant->kind(),
                    [&](const LinearOutput& out) { return plant->SignalIndex(out.signal) >= 0; });
  const std::vector<StateInfo> states(plant->states().begin(), plant->states().end());
  const double position_m = o.position_m.value_or(0.0);
  general = LinearizePlant(*plant, FindSteadyMotion(*plant, InitialState(s, *plant, states),
                                                    position_m, o.velocity_m_s));
  Json point;
  for (std::size_t i = 0; i < states.size(); ++i)
    point[std::string(states[i].name)] = general->point.x[i];
  point["command_v"] = general->point.command_v;
  point["newton_iterations"] = general->point.newton_iterations;
  std::vector<OutputTransferFunction> outputs;
  for (const LinearOutput& out : chosen)
    outputs.push_back({out, out.name == "position" ? general->full
                                                   : OutputTransfer(*plant, *general, out.signal)});
  return WithOutputs(fmt::format("the linearized {} model of {} at position {:g} m, velocity "
                                 "{:g} m/s",
                                 plant->kind(), o.linearize, position_m, o.velocity_m_s),
                     point, std::move(outputs));
}

// The plant from exactly one of --plant, --num/--den, --linearize (paper-eq11 when none).
System ReadPlant(const AnalyzeOptions& o, std::optional<Linearization>& lin,
                 std::optional<PlantLinearization>& general) {
  const int given = !o.plant.empty() + !(o.num.empty() && o.den.empty()) + !o.linearize.empty();
  if (given > 1) throw std::invalid_argument("give one plant: --plant, --num/--den or --linearize");
  if (o.output != "position" && o.linearize.empty())
    throw std::invalid_argument(fmt::format(
        "--output {} needs --linearize: --plant and --num/--den give one transfer function, "
        "whatever its output",
        o.output));
  if (!o.linearize.empty()) return LinearizeScenario(o, lin, general);
  if (!o.num.empty() || !o.den.empty()) {
    if (o.num.empty() || o.den.empty()) throw std::invalid_argument("--num needs --den and back");
    return {"the given plant", TransferFunction(Polynomial(ParseNumbers("--num", o.num)),
                                                Polynomial(ParseNumbers("--den", o.den)))};
  }
  if (!o.plant.empty() && o.plant != "paper-eq11")
    throw std::invalid_argument(fmt::format("--plant {}: unknown; allowed: paper-eq11", o.plant));
  return {
      "paper-eq11: the paper's identified model (eq. 11; units not stated, valve V to cm is "
      "the reading that fits its speeds)",
      PaperEq11()};
}

std::optional<PidTransfer> ReadController(const AnalyzeOptions& o) {
  if (!o.pd.empty() && !o.pid.empty()) throw std::invalid_argument("give --pd or --pid, not both");
  if (!o.pd.empty()) {
    const auto v = ParseNumbers("--pd", o.pd);
    if (v.size() != 2) throw std::invalid_argument("--pd takes KP,KD");
    return PidTransfer{v[0], 0.0, v[1], 0.0};
  }
  if (!o.pid.empty()) {
    const auto v = ParseNumbers("--pid", o.pid);
    if (v.size() != 4) throw std::invalid_argument("--pid takes KP,KI,KD,TF");
    if (v[3] < 0) throw std::invalid_argument("--pid: the derivative filter TF must be >= 0");
    return PidTransfer{v[0], v[1], v[2], v[3]};
  }
  return std::nullopt;
}

Json NumberOrNull(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

Json Roots(const std::vector<Complex>& roots) {
  Json a = Json::array();
  for (const Complex& r : roots) a.push_back({r.real(), r.imag()});
  return a;
}

// Margins only for the open loop: they are what MATLAB's margin means, and those of the closed
// loop T answer no question about the feedback.
Json Describe(const TransferFunction& g, const StepInfoOptions& step_options, bool margins) {
  const bool sampled = g.is_discrete();
  Json j;
  j["transfer_function"] = g.ToString();
  if (sampled) j["sample_time_s"] = g.sample_time_s();
  j["numerator"] = g.num().coefficients();
  j["denominator"] = g.den().coefficients();
  j["poles"] = Roots(g.Poles());
  j["zeros"] = Roots(g.Zeros());
  j["stable"] = g.IsStable();
  j["dc_gain"] = NumberOrNull(g.DcGain());
  const StepInfo s = ComputeStepInfo(g, step_options);
  j["step"] = {{"bounded", s.bounded},
               {"rise_time_s", NumberOrNull(s.rise_time_s)},
               {"settling_time_s", NumberOrNull(s.settling_time_s)},
               {"overshoot_percent", NumberOrNull(s.overshoot_percent)},
               {"undershoot_percent", NumberOrNull(s.undershoot_percent)},
               {"peak", NumberOrNull(s.peak)},
               {"peak_time_s", NumberOrNull(s.peak_time_s)},
               {"steady_state", NumberOrNull(s.steady_state)}};
  if (!margins) return j;
  const Margins m = ComputeMargins(g);
  Json all_gm = Json::array(), all_pm = Json::array();
  for (const Crossing& c : m.gain_margins_db) all_gm.push_back({c.frequency_rad_s, c.margin});
  for (const Crossing& c : m.phase_margins_deg) all_pm.push_back({c.frequency_rad_s, c.margin});
  j["margins"] = {{"gain_margin_db", NumberOrNull(m.gain_margin_db())},
                  {"phase_crossover_rad_s", NumberOrNull(m.phase_crossover_rad_s())},
                  {"phase_margin_deg", NumberOrNull(m.phase_margin_deg())},
                  {"gain_crossover_rad_s", NumberOrNull(m.gain_crossover_rad_s())},
                  {"delay_margin_s", NumberOrNull(m.delay_margin_s())},
                  {"all_gain_margins", all_gm},
                  {"all_phase_margins", all_pm}};
  if (sampled) {
    j["margins"]["delay_margin_samples"] = NumberOrNull(m.delay_margin_s() / g.sample_time_s());
    j["margins"]["of"] = "sampled loop (exact, z-domain)";
  }
  return j;
}

std::string RootList(const Json& roots) {
  std::vector<Complex> r;
  for (const auto& pair : roots) r.emplace_back(pair[0].get<double>(), pair[1].get<double>());
  return FormatRoots(r);
}

std::string Value(const Json& v, const char* format_unit) {
  if (v.is_null()) return "-";
  return fmt::format(fmt::runtime(format_unit), v.get<double>());
}

void PrintSystem(const char* title, const Json& j) {
  fmt::print("\n{}: {}\n", title, j["transfer_function"].get<std::string>());
  fmt::print("  poles      {}\n", RootList(j["poles"]));
  fmt::print("  zeros      {}\n", RootList(j["zeros"]));
  fmt::print("  stable     {}\n", j["stable"].get<bool>() ? "yes" : "no");
  fmt::print("  dc gain    {}\n", j["dc_gain"].is_null()
                                      ? (j.contains("sample_time_s") ? "infinite (a pole at z = 1)"
                                                                     : "infinite (a pole at s = 0)")
                                      : Value(j["dc_gain"], "{:.6g}"));
  const Json& s = j["step"];
  if (s["bounded"].get<bool>()) {
    fmt::print("  step       rise {} (10-90 %), settling {} (2 %), overshoot {}, peak {} {}\n",
               Value(s["rise_time_s"], "{:.6g} s"), Value(s["settling_time_s"], "{:.6g} s"),
               Value(s["overshoot_percent"], "{:.4g} %"), Value(s["peak"], "{:.6g}"),
               s["peak_time_s"].is_null() ? "(the final value, approached as t -> inf)"
                                          : Value(s["peak_time_s"], "at {:.6g} s"));
  } else {
    fmt::print(
        "  step       does not settle (a pole in the right half-plane or on the imaginary axis, or "
        "an integrator): no step metrics\n");
  }
  if (!j.contains("margins")) return;
  const Json& m = j["margins"];
  const bool sampled = m.contains("of");
  if (sampled) fmt::print("  margins of the {}:\n", m["of"].get<std::string>());
  fmt::print(
      "  margins    gain {} at {}, phase {} at {}, delay {}{}\n",
      Value(m["gain_margin_db"], "{:.6g} dB"), Value(m["phase_crossover_rad_s"], "{:.6g} rad/s"),
      Value(m["phase_margin_deg"], "{:.6g} deg"), Value(m["gain_crossover_rad_s"], "{:.6g} rad/s"),
      Value(m["delay_margin_s"], "{:.6g} s"),
      sampled ? Value(m["delay_margin_samples"], " = {:.6g} samples") : "");
  if (m["all_gain_margins"].size() + m["all_phase_margins"].size() > 2) {
    for (const auto& c : m["all_gain_margins"])
      fmt::print("             gain margin {:.6g} dB at {:.6g} rad/s\n", c[1].get<double>(),
                 c[0].get<double>());
    for (const auto& c : m["all_phase_margins"])
      fmt::print("             phase margin {:.6g} deg at {:.6g} rad/s\n", c[1].get<double>(),
                 c[0].get<double>());
  }
}

// With --output all, each output's plant response follows the loop's columns.
void WriteBode(const AnalyzeOptions& o, const TransferFunction& loop,
               const TransferFunction& closed, const std::vector<OutputTransferFunction>& outputs,
               OutputFile& out) {
  const std::vector<double> w = ParseGrid("--bode", o.bode, Spacing::kLogarithmic);
  const std::vector<BodePoint> l = Bode(loop, w), t = Bode(closed, w);
  std::vector<std::vector<BodePoint>> plants;
  std::string csv =
      "frequency_rad_s,magnitude_db,phase_deg,closed_loop_magnitude_db,closed_loop_phase_deg";
  for (const OutputTransferFunction& out : outputs) {
    plants.push_back(Bode(out.g, w));
    csv += fmt::format(",{0}_magnitude_db,{0}_phase_deg", out.output.name);
  }
  csv += "\n";
  for (std::size_t i = 0; i < w.size(); ++i) {
    csv += fmt::format("{},{},{},{},{}", w[i], l[i].magnitude_db, l[i].phase_deg, t[i].magnitude_db,
                       t[i].phase_deg);
    for (const std::vector<BodePoint>& p : plants)
      csv += fmt::format(",{},{}", p[i].magnitude_db, p[i].phase_deg);
    csv += "\n";
  }
  out.Commit(csv, {{"command", "analyze"}, {"bode", o.bode}});
}

int Run(const AnalyzeOptions& o) {
  std::optional<OutputFile> bode_file;
  if (!o.bode.empty()) bode_file.emplace(o.bode_file, "analyze");
  std::optional<Linearization> lin;
  std::optional<PlantLinearization> general;
  const System plant = ReadPlant(o, lin, general);
  const std::optional<PidTransfer> controller = ReadController(o);
  const bool sampled = o.sample_period_s.has_value();
  if (sampled && !controller)
    throw std::invalid_argument(
        "--sample-period-s samples the controller: give it with --pd KP,KD or --pid KP,KI,KD,TF");
  if (!sampled && o.delay_samples != 0.0)
    throw std::invalid_argument(
        "--delay-samples delays the sampled controller's command: give --sample-period-s too");
  if (!(o.delay_samples >= 0.0) || !std::isfinite(o.delay_samples))
    throw std::invalid_argument(fmt::format(
        "--delay-samples {:g}: must be >= 0 (a fraction of a sample allowed)", o.delay_samples));
  if (sampled && (!(*o.sample_period_s > 0.0) || !std::isfinite(*o.sample_period_s)))
    throw std::invalid_argument(
        fmt::format("--sample-period-s {:g}: must be > 0 s", *o.sample_period_s));
  const TransferFunction loop =
      sampled
          ? SampledLoopTransfer({controller->kp, controller->ki, controller->kd, controller->tf_s},
                                plant.g, *o.sample_period_s, o.delay_samples * *o.sample_period_s)
      : controller ? LoopTransfer(*controller, plant.g)
                   : plant.g;
  const TransferFunction closed = Feedback(loop);
  Json j;
  j["plant"] = plant.name;
  if (controller)
    j["controller"] = {{"kp", controller->kp},
                       {"ki", controller->ki},
                       {"kd", controller->kd},
                       {"tf_s", controller->tf_s}};
  if (sampled) {
    j["controller"]["sample_period_s"] = *o.sample_period_s;
    j["controller"]["delay_samples"] = o.delay_samples;
  }
  if (!(o.step.rise_low >= 0.0 && o.step.rise_low < o.step.rise_high && o.step.rise_high <= 1.0))
    throw std::invalid_argument("--rise-limits takes LOW,HIGH with 0 <= LOW < HIGH <= 1");
  if (!(o.step.settling_threshold > 0.0 && o.step.settling_threshold < 1.0))
    throw std::invalid_argument("--settling-threshold must lie in (0, 1)");
  j["open_loop"] = Describe(loop, o.step, true);
  j["closed_loop"] = Describe(closed, o.step, false);
  // Routh's test is the s-plane's; the sampled loop's stability is its poles' moduli.
  const std::optional<RouthTable> routh =
      sampled ? std::nullopt : std::optional<RouthTable>(Routh(closed.den()));
  if (routh)
    j["routh"] = {{"stable", routh->stable},
                  {"rhp_roots", routh->rhp_roots},
                  {"special_case", routh->special_case},
                  {"rows", routh->rows}};
  const bool third_order = plant.g.den().degree() == 3 && plant.g.num().degree() == 0;
  if (routh && controller && controller->ki == 0.0 && controller->tf_s == 0.0 && third_order) {
    const auto range = PdStableKpRange(plant.g, controller->kd);
    j["routh"]["kp_stable_range"] = range ? Json{range->min, range->max} : Json(nullptr);
  }
  if (!o.place.empty()) {
    const auto v = ParseNumbers("--place", o.place);
    if (v.size() != 2) throw std::invalid_argument("--place takes ZETA,WN (damping ratio, rad/s)");
    if (!(v[0] > 0.0))
      throw std::invalid_argument(fmt::format(
          "--place: damping ratio ZETA = {:g} is not allowed; it must be > 0 (a stable pair)",
          v[0]));
    if (!(v[1] > 0.0))
      throw std::invalid_argument(fmt::format(
          "--place: natural frequency WN = {:g} rad/s is not allowed; it must be > 0", v[1]));
    const Placement p = PlacePd(plant.g, v[0], v[1]);
    j["placement"] = {{"reachable", p.reachable}, {"reason", p.reason}};
    if (p.reachable) {
      j["placement"]["kp"] = p.kp;
      j["placement"]["kd"] = p.kd;
      j["placement"]["poles"] = Roots(p.poles);
    }
  }
  if (lin) {
    const PlantParameters p = LoadScenario(o.linearize).RequirePaperPlant("analyze --linearize");
    j["third_order"] = {
        {"transfer_function", lin->third_order.ToString()},
        {"velocity_gain_m_s_per_v", lin->velocity_gain_m_s_per_v},
        {"valve_natural_frequency_rad_s", p.valve_natural_frequency_rad_s},
        {"valve_damping_ratio", p.valve_damping_ratio},
        {"neglected_hydraulic_natural_frequency_rad_s", lin->hydraulic_natural_frequency_rad_s},
        {"neglected_hydraulic_damping_ratio", lin->hydraulic_damping_ratio},
        {"fair", lin->third_order_fair},
        {"paper_eq11_velocity_gain_cm_s_per_v", 9272.0 / 10560.0},
        {"paper_eq11_natural_frequency_rad_s", std::sqrt(10560.0)},
        {"paper_eq11_damping_ratio", 205.5 / (2.0 * std::sqrt(10560.0))}};
  }
  if (general) {
    j["operating_point"] = plant.operating_point;
    j["warnings"] = general->one_sided ? Json::array({*general->one_sided}) : Json::array();
    if (general->one_sided) fmt::print(stderr, "hydroservo: warning: {}\n", *general->one_sided);
  }
  if (o.output != "position") j["output"] = o.output;
  for (const OutputTransferFunction& out : plant.outputs) {
    j["outputs"][std::string(out.output.name)] = Describe(out.g, o.step, false);
    j["outputs"][std::string(out.output.name)]["unit"] = fmt::format("{}/V", out.output.unit);
  }
  if (bode_file) WriteBode(o, loop, closed, plant.outputs, *bode_file);
  if (o.json) {
    std::puts(j.dump(2).c_str());
    return 0;
  }
  fmt::print("hydroservo analyze: {}\n", plant.name);
  if (general) {
    fmt::print("operating point (the steady motion, {} Newton steps):",
               plant.operating_point["newton_iterations"].get<int>());
    for (const auto& [name, value] : plant.operating_point.items())
      if (name != "newton_iterations") fmt::print(" {} {:.6g}", name, value.get<double>());
    fmt::print("\n");
  }
  if (sampled)
    fmt::print(
        "controller sampled every T = {:g} s as the microcontroller runs it: u_k = Kp e_k + I_k - "
        "Kd v_k, I_(k+1) = I_k + Ki T e_k, v_k = a v_(k-1) + (1 - a) (y_k - y_(k-1)) / T with "
        "a = exp(-T / Tf); Kp {:g}, Ki {:g}, Kd {:g}, Tf {:g} s; its command held and delayed "
        "{:g} samples; unity negative feedback\n",
        *o.sample_period_s, controller->kp, controller->ki, controller->kd, controller->tf_s,
        o.delay_samples);
  else if (controller)
    fmt::print(
        "controller C(s) = Kp + Ki/s + Kd s/(Tf s + 1): Kp {:g}, Ki {:g}, Kd {:g}, Tf {:g} s; "
        "unity negative feedback (eq. 13)\n",
        controller->kp, controller->ki, controller->kd, controller->tf_s);
  PrintSystem(sampled      ? "open loop L(z) = C(z) z^-d ZOH[G](z), sampled exactly"
              : controller ? "open loop L = C G"
                           : "open loop (plant)",
              j["open_loop"]);
  PrintSystem("closed loop T = L / (1 + L)", j["closed_loop"]);
  if (routh)
    fmt::print("\nRouth table of {}: {}, {} right-half-plane root(s){}\n",
               PolynomialToString(closed.den(), 's'), routh->stable ? "stable" : "not stable",
               routh->rhp_roots,
               routh->special_case.empty() ? "" : " (" + routh->special_case + " case)");
  if (j["routh"].contains("kp_stable_range")) {
    const Json& r = j["routh"]["kp_stable_range"];
    if (r.is_null()) {
      fmt::print("  no Kp makes the loop stable with Kd = {:g}\n", controller->kd);
    } else {
      fmt::print("  stable for {:.6g} < Kp < {:.6g} with Kd = {:g}\n", r[0].get<double>(),
                 r[1].get<double>(), controller->kd);
    }
  }
  if (j.contains("placement")) {
    const Json& p = j["placement"];
    if (p["reachable"].get<bool>()) {
      fmt::print("\nPD for the wanted poles: Kp = {:.6g}, Kd = {:.6g}; closed-loop poles {}\n",
                 p["kp"].get<double>(), p["kd"].get<double>(), RootList(p["poles"]));
    } else {
      fmt::print("\nPD cannot place those poles: {}\n", p["reason"].get<std::string>());
    }
  }
  if (lin) {
    const Json& t = j["third_order"];
    fmt::print("\nthird-order form (eq. 10) of the linearization: {}\n",
               t["transfer_function"].get<std::string>());
    fmt::print("  velocity gain K {:.6g} m/s per V = {:.6g} cm/s per V (paper's eq. 11: {:.6g})\n",
               t["velocity_gain_m_s_per_v"].get<double>(),
               100 * t["velocity_gain_m_s_per_v"].get<double>(),
               t["paper_eq11_velocity_gain_cm_s_per_v"].get<double>());
    fmt::print("  valve w {:.6g} rad/s, damping {:.4g} (paper's eq. 11: {:.6g} rad/s, {:.4g})\n",
               t["valve_natural_frequency_rad_s"].get<double>(),
               t["valve_damping_ratio"].get<double>(),
               t["paper_eq11_natural_frequency_rad_s"].get<double>(),
               t["paper_eq11_damping_ratio"].get<double>());
    fmt::print(
        "  neglected: the hydraulic resonance at {:.6g} rad/s, damping {:.4g} ({})\n",
        t["neglected_hydraulic_natural_frequency_rad_s"].get<double>(),
        t["neglected_hydraulic_damping_ratio"].get<double>(),
        t["fair"].get<bool>() ? "a fair cut: it lies well above the valve" : "NOT a fair cut here");
  }
  if (!plant.outputs.empty()) {
    fmt::print("\nthe linearization to each output (the loop above is the position's):\n");
    for (const OutputTransferFunction& out : plant.outputs)
      PrintSystem(fmt::format("{} ({}/V)", out.output.what, out.output.unit).c_str(),
                  j["outputs"][std::string(out.output.name)]);
  }
  if (!o.bode.empty()) fmt::print("\nwrote {}\n", o.bode_file);
  return 0;
}

}  // namespace

void AddAnalyzeCommand(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<AnalyzeOptions>();
  CLI::App* cmd = app.add_subcommand(
      "analyze", "poles, zeros, step metrics, margins and Routh for a plant and its closed loop");
  cmd->add_option("--plant", o->plant, "built-in plant: paper-eq11 (the default)");
  cmd->add_option("--num", o->num,
                  "plant numerator coefficients, highest power first (s in rad/s; the gain in "
                  "output units per V)");
  cmd->add_option("--den", o->den, "plant denominator coefficients, highest power first");
  cmd->add_option("--linearize", o->linearize,
                  "linearize the plant of this scenario (command V to position m, or --output)");
  cmd->add_option("--output", o->output,
                  "the output of --linearize the plant, the loop and --bode are taken to: "
                  "position (m), force (the piston force N: A1 P1 - A2 P2, A P_L on the paper's "
                  "plant), cap_pressure, rod_pressure (Pa; the two-chamber plant), load_pressure "
                  "(Pa), or all (the loop on the position, and each output's transfer function "
                  "and Bode columns)")
      ->capture_default_str();
  cmd->add_option("--spool-position-m", o->spool_position_m,
                  "operating point for --linearize of the paper's plant (m, default 0)");
  cmd->add_option("--load-pressure-pa", o->load_pressure_pa,
                  "operating point for --linearize of the paper's plant (Pa, default 0)");
  cmd->add_option("--position-m", o->position_m,
                  "operating point for --linearize of the two-chamber plant: the piston's "
                  "position from mid-stroke (m, default 0); the spool and pressures are solved "
                  "for");
  cmd->add_option("--velocity-m-s", o->velocity_m_s,
                  "operating point for --linearize: the piston's velocity (m/s; positive extends)")
      ->capture_default_str();
  cmd->add_option("--pd", o->pd,
                  "KP,KD: C(s) = Kp + Kd s in series, unity feedback (eq. 13-15), in the plant's "
                  "units: V/cm and V s/cm on paper-eq11 (its output is in cm: the paper's Kp = "
                  "10), V/m and V s/m with --linearize (Kp = 1000 is the same gain)");
  cmd->add_option("--pid", o->pid,
                  "KP,KI,KD,TF: C(s) = Kp + Ki/s + Kd s/(Tf s + 1): Kp in V per output unit "
                  "(V/cm on paper-eq11, V/m with --linearize), Ki in V/(unit s), Kd in V s/unit, "
                  "Tf in s");
  cmd->add_option("--sample-period-s", o->sample_period_s,
                  "T: run --pd/--pid sampled every T s as the microcontroller does (its "
                  "difference equation, Tf the velocity filter's time constant, the command held): "
                  "the loop and its margins exactly in z, with the plant's zero-order-hold "
                  "discretization");
  cmd->add_option("--delay-samples", o->delay_samples,
                  "the sampled command's delay in samples (the delay line's N; a fraction of a "
                  "sample is modelled exactly, by the modified z-transform)")
      ->capture_default_str();
  cmd->add_option("--place", o->place,
                  "ZETA,WN: the PD gains for a dominant pair of damping ZETA and natural "
                  "frequency WN (rad/s), on a third-order plant");
  cmd->add_option("--bode", o->bode,
                  "LO:HI:N: write the Bode data of the open and the closed loop as CSV at N "
                  "frequencies from LO to HI rad/s in equal ratios (logspace), or at a list "
                  "W1,W2,... (rad/s)");
  cmd->add_option("--bode-file", o->bode_file, "where --bode writes")->capture_default_str();
  cmd->add_option("--settling-threshold", o->step.settling_threshold,
                  "settling band as a fraction of the peak error, 0.02 = 2 % (stepinfo's "
                  "SettlingTimeThreshold)")
      ->capture_default_str();
  cmd->add_option_function<std::string>(
      "--rise-limits",
      [o](const std::string& text) {
        const auto v = ParseNumbers("--rise-limits", text);
        if (v.size() != 2) throw std::invalid_argument("--rise-limits takes LOW,HIGH");
        o->step.rise_low = v[0];
        o->step.rise_high = v[1];
      },
      "LOW,HIGH fractions of the step for the rise time (default 0.1,0.9)");
  cmd->add_flag("--json", o->json, "print JSON");
  cmd->callback([o, &exit_code] { exit_code = Run(*o); });
}

}  // namespace hydroservo::cli
