#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "io/output_folder.h"
#include "io/run_manifest.h"
#include "io/scenario_file.h"
#include "model/signal_names.h"
#include "report/render.h"
#include "simulation/scenario_firmware.h"
#include "study/compare.h"

namespace hydroservo::cli {
namespace {

struct CompareOptions {
  std::string scenario;
  std::vector<std::string> controllers;  ///< empty: every one the plant supports
  std::string out;
  bool json = false;
};

nlohmann::ordered_json OrNull(const std::optional<double>& v) {
  return v ? nlohmann::ordered_json(*v) : nlohmann::ordered_json(nullptr);
}

nlohmann::ordered_json GainsJson(const NamedValues& gains) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (const auto& [key, value] : gains.entries) j[key] = value;
  return j;
}

// How a row's gains came: the file's, the paper's, designed for the plant.
std::string Origin(const ComparisonRow& r) {
  return r.origin == "file" ? "the file's" : r.origin == "paper" ? "the paper's" : "designed";
}

std::string Cell(const std::optional<double>& v, double scale, int digits) {
  return v ? fmt::format("{:.{}f}", *v * scale, digits) : std::string("-");
}

int Run(const CompareOptions& o) {
  const Scenario base = o.scenario.empty() ? DefaultScenario() : LoadScenario(o.scenario);
  // Held from before the runs: a second command into the folder is refused at once.
  std::optional<OutputFolder> folder;
  if (!o.out.empty()) folder.emplace(o.out, "compare");
  const std::vector<std::string> names =
      o.controllers.empty() ? DefaultComparedControllers(base) : o.controllers;
  bool removed = false;
  PositionLoopBase(base, &removed);
  // compare runs designed laws in floating point; a file's firmware build is not one of them,
  // and a row must not pass for it.
  if (const auto law = FirmwareLaw(base.controller); law && law->firmware)
    fmt::print(stderr,
               "hydroservo: warning: each controller runs in floating point; the file's "
               "[controller] firmware = true{} is not applied here (simulate runs it)\n",
               law->firmware_target == FirmwareTarget::kHost ? "" : " and its target");
  const std::vector<ComparisonRow> rows = CompareControllers(base, names);
  const auto* own_step = std::get_if<StepShape>(&base.reference.shape());
  const std::string step_label =
      DescribeStep(own_step && base.reference.is_step() ? *own_step : ComparisonStep(base),
                   base.initial_state.Find(signal_name::kPositionM).value_or(0.0));
  bool press_scaled = false;
  PressStrokeFor(base, &press_scaled);
  if (folder) {
    Figure step{"compare_step", {{step_label, "time (s)", "position (mm)", {}}}};
    Figure press{"compare_press", {{"press stroke: tracking error", "time (s)", "error (mm)", {}}}};
    for (const ComparisonRow& r : rows) {
      PlotSeries a{r.controller, {}, {}}, b{r.controller, {}, {}};
      const auto t_step = r.step_signals.Column(signal_name::kTimeS),
                 y_step = r.step_signals.Column(signal_name::kPositionM);
      for (std::size_t i = 0; i < t_step.size(); ++i)
        a.x.push_back(t_step[i]), a.y.push_back(y_step[i] * 1e3);
      const auto t_press = r.press_signals.Column(signal_name::kTimeS),
                 ref = r.press_signals.Column(signal_name::kReferenceM),
                 y_press = r.press_signals.Column(signal_name::kPositionM);
      for (std::size_t i = 0; i < t_press.size(); ++i)
        b.x.push_back(t_press[i]), b.y.push_back((ref[i] - y_press[i]) * 1e3);
      step.plots[0].series.push_back(a);
      press.plots[0].series.push_back(b);
    }
    RunFiles files(folder->dir());
    RenderFigures({step, press}, files);
    files.Commit({{"command", "compare"}, {"scenario", o.scenario}, {"controllers", names}});
  }
  if (o.json) {
    nlohmann::ordered_json j = nlohmann::ordered_json::array();
    for (const ComparisonRow& r : rows)
      j.push_back({{"controller", r.controller},
                   {"origin", r.origin},
                   {"gains", GainsJson(r.gains)},
                   {"step", step_label},
                   {"step_verdict", r.step_verdict},
                   {"rise_time_s", OrNull(r.step.rise_time_s)},
                   {"settling_time_s", OrNull(r.step.settling_time_s)},
                   {"overshoot_percent", OrNull(r.step.overshoot_percent)},
                   {"steady_state_error_m", OrNull(r.step.steady_state_error_m)},
                   {"rms_tracking_error_m", OrNull(r.press.rms_tracking_error_m)},
                   {"max_tracking_error_m", OrNull(r.press.max_tracking_error_m)},
                   {"max_abs_load_pressure_pa",
                    std::max(r.step.max_abs_load_pressure_pa, r.press.max_abs_load_pressure_pa)},
                   {"control_effort_v", r.control_effort_v}});
    std::puts(j.dump(2).c_str());
    return 0;
  }
  fmt::print("hydroservo compare: {} on the same plant and microcontroller\n",
             o.scenario.empty() ? "built-in default scenario" : o.scenario);
  if (removed)
    fmt::print(
        "  the position loops run without the press cycle's workpiece (the cycle leaves position "
        "control at contact)\n");
  fmt::print("  on {} and the press stroke{}\n", step_label,
             press_scaled ? " (its 150 mm scaled down to 80 % of this plant's half stroke, the "
                            "same motion in time)"
                          : "");
  fmt::print("  {:<9} {:<11} {:<12} {:>9} {:>11} {:>10} {:>9} {:>12} {:>12} {:>10} {:>10}\n", "",
             "gains", "step", "rise (s)", "settle (s)", "overshoot", "sse (mm)", "press rms",
             "press max", "peak P_L", "effort");
  fmt::print("  {:<9} {:<11} {:<12} {:>9} {:>11} {:>10} {:>9} {:>12} {:>12} {:>10} {:>10}\n", "",
             "", "", "", "", "(%)", "", "(mm)", "(mm)", "(MPa)", "(V rms)");
  for (const ComparisonRow& r : rows)
    fmt::print(
        "  {:<9} {:<11} {:<12} {:>9} {:>11} {:>10} {:>9} {:>12} {:>12} {:>10.3f} {:>10.3f}\n",
        r.controller, Origin(r), r.step_verdict, Cell(r.step.rise_time_s, 1, 4),
        Cell(r.step.settling_time_s, 1, 4), Cell(r.step.overshoot_percent, 1, 3),
        Cell(r.step.steady_state_error_m, 1e3, 3), Cell(r.press.rms_tracking_error_m, 1e3, 3),
        Cell(r.press.max_tracking_error_m, 1e3, 3),
        std::max(r.step.max_abs_load_pressure_pa, r.press.max_abs_load_pressure_pa) * 1e-6,
        r.control_effort_v);
  for (const ComparisonRow& r : rows) {
    std::string gains;
    for (const auto& [key, value] : r.gains.entries)
      gains += fmt::format("{}{} = {:g}", gains.empty() ? "" : ", ", key, value);
    fmt::print("  {} gains ({}): {}\n", r.controller, Origin(r), gains);
  }
  for (const ComparisonRow& r : rows)
    if (r.step_verdict == "oscillating")
      fmt::print(stderr,
                 "hydroservo: warning: compare: {} ends the step in a sustained oscillation of "
                 "+-{:.4f} mm at {:.3g} Hz: its rise and overshoot are a limit cycle's\n",
                 r.controller, r.step.oscillation->amplitude_m * 1e3,
                 r.step.oscillation->frequency_hz);
  if (!o.out.empty())
    fmt::print("  wrote compare_step and compare_press (SVG, PNG) in {}\n", o.out);
  return 0;
}

}  // namespace

void AddCompareCommand(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<CompareOptions>();
  CLI::App* cmd = app.add_subcommand(
      "compare", "controllers on the same plant: the step and the press stroke, side by side");
  cmd->add_option("scenario", o->scenario, "scenario file (TOML); none: the built-in default");
  cmd->add_option("--controllers", o->controllers,
                  "pd, pid, statefb, smc, fl; default: every one the plant supports (all five on "
                  "the paper's plant, pd, pid, smc on the two-chamber plant)")
      ->delimiter(',');
  cmd->add_option("--out", o->out, "also plot the responses into this folder");
  cmd->add_flag("--json", o->json, "print JSON");
  cmd->callback([o, &exit_code] { exit_code = Run(*o); });
}

}  // namespace hydroservo::cli
