#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include <fmt/format.h>

#include "cli/commands.h"
#include "cli/progress.h"
#include "control/firmware_report.h"
#include "io/metrics_json.h"
#include "io/output_folder.h"
#include "io/run_manifest.h"
#include "io/run_metrics_json.h"
#include "io/scenario_file.h"
#include "io/streamed_run.h"
#include "model/plant_kinds.h"
#include "simulation/end_stop_contacts.h"
#include "simulation/force_metrics.h"
#include "simulation/metrics.h"
#include "simulation/result_warnings.h"
#include "simulation/scenario_firmware.h"
#include "simulation/simulator.h"
#include "simulation/supply_extremes.h"

namespace hydroservo::cli {
namespace {

struct SimulateCommandOptions {
  std::string scenario;
  std::string out = "hydroservo-out";
  bool json = false;
  bool quiet = false;
  int progress_every_s = 0;  // --progress: a line every so many seconds, 0 none
};

std::string Seconds(const std::optional<double>& v) {
  return v ? fmt::format("{:.4f} s", *v) : std::string("-");
}

void PrintForceMetrics(const ForceMetrics& f) {
  fmt::print("  {:<26} cap {:.4f} MPa, rod {:.4f} MPa (lowest of either {:.4f} MPa)\n",
             "peak chamber pressure", f.max_cap_pressure_pa * 1e-6, f.max_rod_pressure_pa * 1e-6,
             f.min_chamber_pressure_pa * 1e-6);
  fmt::print("  {:<26} {:.1f} N\n", "peak |piston force|", f.max_abs_piston_force_n);
  if (f.press) {
    fmt::print("  {:<26} {}: {}\n", "press verdict", ToString(f.press->outcome), f.press->reason);
    fmt::print("  {:<26} {:.1f} N at {:.3f} s{}\n", "peak workpiece force", f.press->peak_force_n,
               f.press->peak_at_s, f.press->overshot ? ", above the band" : "");
  }
  if (!f.dwell) return;
  fmt::print(
      "  {:<26} from {:.3f} s for {:.3f} s: workpiece force {:.1f} N mean, max error {:.1f} N "
      "(piston force {:.1f} N mean)\n",
      "press dwell", f.dwell->start_s, f.dwell->covered_s, f.dwell->mean_external_force_n,
      f.dwell->max_external_force_error_n, f.dwell->mean_piston_force_n);
}

// Two lines: where the pump's work went, then the efficiency and what the balance leaves.
void PrintEnergyBalance(const EnergyBalance& e) {
  fmt::print(
      "  {:<26} pump {:.4g} J: relief {:.4g}, valve {:.4g}, leakage {:.4g}, stored {:.4g}, "
      "load {:.4g} J\n",
      "energy", e.pump_work_j, e.relief_loss_j, e.valve_throttling_loss_j, e.leakage_loss_j,
      e.stored_energy_change_j, e.load_work_j);
  fmt::print("  {:<26} efficiency {} (load / energy put in), balance residual {:.2g} J\n", "",
             e.efficiency ? fmt::format("{:.2f} %", 100.0 * *e.efficiency) : std::string("none"),
             e.balance_residual_j);
}

void PrintSummary(const std::string& name, const Scenario& s, const RunMetrics& m,
                  const std::optional<ForceMetrics>& force, const SolverCounters& c,
                  const SolverChoice& choice, const std::optional<FirmwareGains>& firmware,
                  const std::optional<ProcessorLoad>& processor,
                  const std::vector<EndStopContact>& contacts,
                  const std::optional<SupplyExtremes>& supply, const EnergyBalance& energy,
                  const std::filesystem::path& dir, std::size_t rows) {
  fmt::print("hydroservo simulate: {}\n", name);
  fmt::print("  {}, {:g} s\n", DescribeController(s), s.duration_s);
  // Each gain in full digits, designed ones included: the [controller] lines that rerun it.
  const NamedValues gains = ControllerGains(s.controller);
  if (!gains.entries.empty()) {
    fmt::print("  gains, designed ones included ([controller] kind = \"{}\"):\n",
               ControllerKind(s.controller));
    for (const auto& [key, value] : gains.entries) fmt::print("    {} = {}\n", key, value);
  }
  if (firmware && !processor)
    fmt::print(
        "  firmware: firmware/hs_pid.c ran in the loop (fixed point, on the ADC's and the PWM's "
        "counts), its gains:\n{}",
        FirmwareReportTable(*firmware, "    "));
  if (firmware && processor)
    fmt::print(
        "  firmware: its ELF ran on an emulated {} at {:g} MHz (simavr: processor in the loop; "
        "ADC0 in, PWM register and direction bit out), its gains:\n{}"
        "  processor: {} to {} cycles per sample (mean {:.1f}) of the {} in a {:g} s period: CPU "
        "load {:.2f} % at most ({:.2f} % mean); outputs written at most {} cycles after the "
        "timer's interrupt (the ADC's conversion included)\n",
        processor->mcu, processor->clock_hz * 1e-6, FirmwareReportTable(*firmware, "    "),
        processor->min_cycles, processor->max_cycles, processor->mean_cycles,
        processor->period_cycles,
        static_cast<double>(processor->period_cycles) / processor->clock_hz,
        100.0 * processor->max_load(), 100.0 * processor->mean_load(),
        processor->max_latency_cycles);
  fmt::print("\n");
  if (m.coarse_grid) {
    fmt::print(
        "  {:<26} none: the output grid (output_step_s = {:g} s) is coarser than the {:g} s "
        "that peaks and crossings need\n",
        "metrics", s.output_step_s, kCoarsestMetricsGridS);
  } else if (s.reference.is_step() && s.tracks_reference() && m.unsettled) {
    fmt::print(
        "  {:<26} none: the run ends before the response settles (it must stay within "
        "2 % and stop drifting over the last tenth of the run); make duration_s longer\n",
        "step metrics");
  } else if (s.reference.is_step() && s.tracks_reference()) {
    fmt::print("  {:<26} {}\n", "rise time (10-90 %)", Seconds(m.rise_time_s));
    if (m.oscillation && !m.settling_time_s)
      fmt::print("  {:<26} none: it ends in a sustained oscillation of +-{:.4f} mm at {:.3g} Hz\n",
                 "settling time (2 %)", m.oscillation->amplitude_m * 1e3,
                 m.oscillation->frequency_hz);
    else
      fmt::print("  {:<26} {}\n", "settling time (2 %)", Seconds(m.settling_time_s));
    fmt::print("  {:<26} {}\n", "overshoot",
               m.overshoot_percent ? fmt::format("{:.3f} %", *m.overshoot_percent) : "-");
    fmt::print(
        "  {:<26} {}\n", "steady-state error",
        m.steady_state_error_m ? fmt::format("{:.4f} mm", *m.steady_state_error_m * 1e3) : "-");
    if (m.oscillation)
      fmt::print(
          "  {:<26} +-{:.4f} mm at {:.3g} Hz about {:.4f} mm (the step metrics use that "
          "mean as the final value)\n",
          "limit cycle", m.oscillation->amplitude_m * 1e3, m.oscillation->frequency_hz,
          m.oscillation->mean_m * 1e3);
  }
  if (m.rms_tracking_error_m)
    fmt::print("  {:<26} {:.4f} mm (max {:.4f} mm)\n", "rms tracking error",
               *m.rms_tracking_error_m * 1e3, *m.max_tracking_error_m * 1e3);
  fmt::print("  {:<26} {:.4f} mm\n", "final position", m.final_position_m * 1e3);
  if (!m.coarse_grid) {
    fmt::print("  {:<26} {:.4f} m/s\n", "peak speed", m.peak_speed_m_s);
    // Against what fed the valve: a pump's peak p_s, not the plant's nominal P_s.
    fmt::print("  {:<26} {:.4f} MPa ({})\n", force ? "peak |P1 - P2|" : "peak |load pressure|",
               m.max_abs_load_pressure_pa * 1e-6,
               supply ? fmt::format("peak p_s = {:.4f} MPa", supply->peak_pa * 1e-6)
                      : fmt::format("P_s = {:g} MPa", RangesOf(s.plant).supply_pressure_pa * 1e-6));
  }
  if (supply)
    fmt::print("  {:<26} min {:.4f} MPa at {:.3f} s, peak {:.4f} MPa at {:.3f} s\n",
               "supply pressure (pump)", supply->min_pa * 1e-6, supply->min_at_s,
               supply->peak_pa * 1e-6, supply->peak_at_s);
  if (force) PrintForceMetrics(*force);
  fmt::print("  {:<26} {}\n", "end stops",
             contacts.empty() ? std::string("not touched") : DescribeEndStopContacts(contacts));
  PrintEnergyBalance(energy);
  fmt::print(
      "  {:<26} {}: {} steps ({} rejected), {} rhs evaluations, {} samples, {} spool-stop "
      "events\n",
      "solver", ToString(c.method), c.steps, c.rejected_steps, c.rhs_evaluations,
      c.controller_samples, c.spool_stop_events);
  fmt::print("  {:<26} {}\n\n", "", Explain(choice));
  fmt::print("  wrote {} ({} rows) and {}\n", (dir / "signals.csv").string(), rows,
             (dir / "metrics.json").string());
}

// A long run shows how far it has come: the simulator polls at every output instant. Its rows
// go to signals.csv's temporary as they are made.
SimulationResult SimulateWithProgress(const Scenario& s, bool quiet, int progress_every_s,
                                      AtomicFile& signals_csv) {
  ProgressLine progress("simulate", quiet, progress_every_s);
  if (!progress.enabled()) return SimulateStreamed(s, signals_csv);
  const double instants = std::floor(s.duration_s / s.output_step_s + 1e-9) + 1.0;
  double polled = 0.0;
  const auto detail = [&] {
    return fmt::format("t = {:.4g} of {:g} s, {:.0f} rows", (polled - 1.0) * s.output_step_s,
                       s.duration_s, polled);
  };
  SimulationResult r =
      SimulateStreamed(s, signals_csv, {.poll = [&] {
                         ++polled;
                         if (progress.DrawDue())
                           progress.Fraction(polled / instants, detail(),
                                             PerSecond(polled, progress.elapsed_s(), "rows"));
                       }});
  progress.Finish(polled / instants, detail(), PerSecond(polled, progress.elapsed_s(), "rows"));
  return r;
}

int Run(const SimulateCommandOptions& o) {
  const Scenario s = o.scenario.empty() ? DefaultScenario() : LoadScenario(o.scenario);
  const std::string name =
      o.scenario.empty() ? "the paper's closed loop (built-in default scenario)" : o.scenario;
  // On stderr, before the run: a likely unit slip, a gain the firmware drops or moves by more
  // than 1 % (another loop runs), a command the valve clips.
  for (const std::string& w : RunWarnings(s))
    std::fprintf(stderr, "hydroservo: warning: %s\n", w.c_str());
  // Held from before the run: a second run into the folder is refused at once, not after its work.
  const OutputFolder folder(o.out, "simulate");
  // Nothing is written before the run has succeeded: the rows stream to a temporary, which a
  // failed run removes; each file is replaced atomically.
  const std::filesystem::path& dir = folder.dir();
  RunFiles files(dir);
  // The signals the metrics read, the rest on disk only.
  const SimulationResult r =
      SimulateWithProgress(s, o.quiet, o.progress_every_s, files.Add("signals.csv"));
  const RunMetrics m = ComputeMetrics(r.signals, s.reference, s.tracks_reference());
  const std::optional<FirmwareGains> firmware = RunFirmwareGains(s);
  const std::optional<ForceMetrics> force = ComputeForceMetrics(r.signals, PressDwell(s));
  for (const std::string& w : ResultWarnings(s, r))
    std::fprintf(stderr, "hydroservo: warning: %s\n", w.c_str());
  const std::vector<EndStopContact> contacts =
      EndStopContacts(r.signals, RangesOf(s.plant).half_stroke_m);
  const std::string metrics = RunMetricsJson(s, r, m).dump(2) + "\n";
  files.Add("metrics.json").Write(metrics);
  files.Commit({{"command", "simulate"}, {"scenario", name}, {"rows", r.signals.size()}});
  if (o.json) {
    std::fputs(metrics.c_str(), stdout);
  } else {
    PrintSummary(name, s, m, force, r.counters, r.solver, firmware, r.processor, contacts,
                 ComputeSupplyExtremes(s, r.signals), r.energy, dir, r.signals.size());
  }
  return 0;
}

}  // namespace

void AddSimulateCommand(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<SimulateCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "simulate", "run a scenario (default: the paper's closed loop) and write its signals");
  cmd->add_option("scenario", o->scenario, "scenario file (TOML); none: the built-in default");
  cmd->add_option("--out", o->out, "output folder for signals.csv and metrics.json")
      ->capture_default_str();
  cmd->add_flag("--json", o->json, "print metrics.json to standard output");
  AddQuietFlag(*cmd, o->quiet);
  AddProgressOption(*cmd, o->progress_every_s);
  cmd->callback([o, &exit_code] { exit_code = Run(*o); });
}

}  // namespace hydroservo::cli
