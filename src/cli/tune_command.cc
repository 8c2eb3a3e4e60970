#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "cli/progress.h"
#include "io/output_file.h"
#include "io/run_metrics_json.h"
#include "io/scenario_file.h"
#include "io/scenario_toml.h"
#include "report/tuning_text.h"
#include "simulation/force_metrics.h"
#include "simulation/metrics.h"
#include "simulation/simulation_error.h"
#include "study/tuning.h"

namespace hydroservo::cli {
namespace {

struct TuneCliOptions {
  std::string scenario;
  TuningOptions tuning;
  std::string loop = "position";  ///< --loop, parsed where Tune checked it
  std::string out;                ///< the tuned scenario's file; empty: none
  bool json = false;
  bool quiet = false;
};

nlohmann::ordered_json NumberOrNull(double v) {
  return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
}

// "8.99 dB at 171 rad/s", or why there is none.
std::string Margin(double margin, double at_rad_s, const char* unit, const char* none) {
  if (!std::isfinite(margin)) return none;
  return fmt::format("{:.2f} {} at {:.4g} rad/s", margin, unit, at_rad_s);
}

// ", delay 0.0213 s = 21.3 samples" for a sampled loop's margins; empty for a continuous one's.
std::string DelayMargin(double delay_s, double sample_period_s) {
  if (!(sample_period_s > 0.0)) return "";
  if (!std::isfinite(delay_s)) return ", delay infinite";
  return fmt::format(", delay {:.4g} s = {:.4g} samples", delay_s, delay_s / sample_period_s);
}

std::string Seconds(const std::optional<double>& v) {
  return v ? fmt::format("{:.4f} s", *v) : std::string("-");
}

std::string Description(const TuningResult& r) {
  if (r.loop == TuningLoop::kForce)
    return "the press cycle's force PI (force_kp_v_per_n, force_ki_v_per_n_s), minimizing the "
           "ITAE of the piston force from contact through the starting design's dwell (over "
           "the start's)";
  const bool pid = r.controller == TunedLaw::kPid;
  const std::string gains = pid ? "Kp, Ki and Kd" : "Kp and Kd";
  const std::string what =
      r.kind == "press_cycle"
          ? fmt::format("the press cycle's position PID ({}; approach and return)", gains)
      : pid ? fmt::format("{} tuned, the velocity feedforward held at {:g} V s/m", gains,
                          r.velocity_feedforward_v_s_per_m)
            : gains + " tuned; the kind has no integral and no feedforward";
  return what +
         ", minimizing the ITAE of the scenario's reference and the press stroke (each over the "
         "starting design's)";
}

// The model whose closed loop has the least damped pole; null when every pole is real.
const ModelMargins* LeastDampedModel(const TuningResult& r) {
  const ModelMargins* worst = nullptr;
  for (const ModelMargins& m : r.models)
    if (std::isfinite(m.least_damped_rad_s) &&
        (!worst || m.least_damping_ratio < worst->least_damping_ratio))
      worst = &m;
  return worst;
}

int Run(const TuneCliOptions& o) {
  const Scenario base = o.scenario.empty() ? DefaultScenario() : LoadScenario(o.scenario);
  // As simulate warns, before the search: a likely unit slip explains a refusal that follows (a
  // supply typed in bar was refused as "faster than the valve opens").
  for (const std::string& w : RunWarnings(base))
    std::fprintf(stderr, "hydroservo: warning: %s\n", w.c_str());
  // A base the file cannot hold is refused before the search, not after it.
  if (!o.out.empty()) ScenarioToToml(base);
  // And a folder it cannot be written to, or one in use: held from before the search.
  std::optional<OutputFile> out;
  if (!o.out.empty()) out.emplace(o.out, "tune");
  TuningOptions options = o.tuning;
  ProgressLine progress("tune", o.quiet);
  options.progress = [&progress](const TuningProgress& p) {
    if (!progress.DrawDue()) return;
    progress.Fraction(static_cast<double>(p.evaluation) / p.max_evaluations,
                      fmt::format("evaluation {} of at most {}, best objective {:.4f}",
                                  p.evaluation, p.max_evaluations, p.best_objective));
  };
  options.loop = ParseTuningLoop(o.loop);
  const TuningResult r = Tune(base, options);
  progress.Clear();
  // The tuned loop as `simulate` runs it: the base's reference with the tuned controller.
  // The last gains of an infeasible search may not run: the report says so, without metrics.
  std::optional<SimulationResult> run;
  try {
    run = Simulate(r.tuned);
  } catch (const SimulationError& e) {
    if (r.feasible) throw;
    std::fprintf(stderr, "hydroservo: warning: tune: the last gains' run stops: %s\n", e.what());
  }
  const RunMetrics m =
      run ? ComputeMetrics(run->signals, r.tuned.reference, r.tuned.tracks_reference())
          : RunMetrics{};
  const std::optional<ForceMetrics> force =
      run ? ComputeForceMetrics(run->signals, PressDwell(r.tuned)) : std::nullopt;
  // Each model's own: the least damped pole overall may be another model's, below 0 dB.
  for (const ModelMargins& w : r.models)
    if (w.closed_loop_stable && w.least_damping_ratio < kLightDampingRatio &&
        w.least_damped_loop_peak_db >= 0.0)
      std::fprintf(stderr,
                   "hydroservo: warning: tune: a lightly damped resonance lifts the loop above 0 "
                   "dB: closed-loop damping ratio %.3f at %.4g rad/s (%s), below %g, with the loop "
                   "gain peaking at %+.1f dB there; a disturbance rings for many periods\n",
                   w.least_damping_ratio, w.least_damped_rad_s, w.label.c_str(), kLightDampingRatio,
                   w.least_damped_loop_peak_db);
  // Margins met on the linear models do not make a press that holds its force.
  if (force && force->press && force->press->outcome != PressOutcome::kHeld)
    std::fprintf(stderr, "hydroservo: warning: tune: the tuned press cycle is %s: %s\n",
                 ToString(force->press->outcome), force->press->reason.c_str());
  if (o.json) {
    // The keys of `kind`, each gain the run used: the [controller] table's own.
    nlohmann::ordered_json j{
        {"loop", ToString(r.loop)}, {"controller", ToString(r.controller)}, {"kind", r.kind}};
    for (const TunedGain& g : r.gains) j[g.key] = g.tuned;
    nlohmann::ordered_json models = nlohmann::ordered_json::array();
    for (const ModelMargins& mm : r.models)
      models.push_back({{"model", mm.label},
                        {"gain_margin_db", NumberOrNull(mm.gain_margin_db)},
                        {"phase_crossover_rad_s", NumberOrNull(mm.phase_crossover_rad_s)},
                        {"phase_margin_deg", NumberOrNull(mm.phase_margin_deg)},
                        {"gain_crossover_rad_s", NumberOrNull(mm.gain_crossover_rad_s)},
                        {"closed_loop_stable", mm.closed_loop_stable},
                        {"least_damping_ratio", mm.least_damping_ratio},
                        {"least_damped_rad_s", NumberOrNull(mm.least_damped_rad_s)},
                        {"least_damped_loop_peak_db", NumberOrNull(mm.least_damped_loop_peak_db)}});
    const bool sampled = r.sample_period_s > 0.0;
    if (sampled)
      for (std::size_t i = 0; i < r.models.size(); ++i)
        models[i]["delay_margin_s"] = NumberOrNull(r.models[i].delay_margin_s);
    j.update(nlohmann::ordered_json{
        {"objective", r.objective},
        {"initial_objective", r.initial_objective},
        {"feasible", r.feasible},
        {"infeasibility", r.feasible ? nlohmann::ordered_json(nullptr)
                                     : nlohmann::ordered_json(TuningInfeasibility(r))},
        {"closed_loop_stable", r.closed_loop_stable},
        {"gain_margin_db", NumberOrNull(r.gain_margin_db)},
        {"phase_crossover_rad_s", NumberOrNull(r.phase_crossover_rad_s)},
        {"phase_margin_deg", NumberOrNull(r.phase_margin_deg)},
        {"gain_crossover_rad_s", NumberOrNull(r.gain_crossover_rad_s)},
        {"models", models},
        {"simulation_check", SimulationCheckSummary(r.simulation_check)},
        {"evaluations", r.evaluations},
        {"search_status", ToString(r.search_status)},
        {"message", SearchSummary(r)},
        {"notes", r.notes},
        {"metrics", run ? RunMetricsJson(r.tuned, *run, m) : nlohmann::ordered_json(nullptr)}});
    if (sampled)  // the keys a continuous loop's margins have not, after the common ones
      j.update(nlohmann::ordered_json{
          {"margins_of", "sampled loop (exact, z-domain)"},
          {"sample_period_s", r.sample_period_s},
          {"delay_margin_s", NumberOrNull(r.delay_margin_s)},
          {"delay_margin_samples", NumberOrNull(r.delay_margin_s / r.sample_period_s)}});
    std::puts(j.dump(2).c_str());
  } else {
    const bool sampled = r.sample_period_s > 0.0;
    fmt::print(
        "hydroservo tune: [controller] kind = \"{}\": {},\n  subject to gain margin >= {:g} dB "
        "and phase margin >= {:g} deg of the {} on each model\n\n",
        r.kind, Description(r), o.tuning.min_gain_margin_db, o.tuning.min_phase_margin_deg,
        sampled ? fmt::format("sampled loop (exact, z-domain, T = {:g} s)", r.sample_period_s)
                : std::string("linearized loop"));
    for (const std::string& note : r.notes) fmt::print("  note: {}\n", note);
    if (!r.notes.empty()) fmt::print("\n");
    fmt::print("  {:<34} {:>12} {:>12}\n", "", "start", r.feasible ? "tuned" : "last (fails)");
    for (const TunedGain& g : r.gains)
      fmt::print("  {:<34} {:>12.5g} {:>12.5g}{}\n", fmt::format("{} ({})", g.key, g.unit), g.start,
                 g.tuned, g.searched ? "" : "  (kept)");
    fmt::print("  {:<34} {:>12.4f} {:>12.4f}\n", "objective", r.initial_objective, r.objective);
    fmt::print(
        "\n  margins of the {} {}the smallest over {} model{}): gain {}, phase {}{}{}\n",
        r.feasible ? "tuned" : "last", sampled ? "sampled loop (exact, z-domain; " : "loop (",
        r.models.size(), r.models.size() == 1 ? "" : "s",
        Margin(r.gain_margin_db, r.phase_crossover_rad_s, "dB", "infinite (no phase crossover)"),
        Margin(r.phase_margin_deg, r.gain_crossover_rad_s, "deg", "none (no gain crossover)"),
        DelayMargin(r.delay_margin_s, r.sample_period_s),
        r.closed_loop_stable ? "" : "; the closed loop is UNSTABLE");
    if (r.models.size() > 1)
      for (const ModelMargins& mm : r.models)
        fmt::print("    {:<44} gain {}, phase {}{}{}\n", mm.label,
                   Margin(mm.gain_margin_db, mm.phase_crossover_rad_s, "dB", "infinite"),
                   Margin(mm.phase_margin_deg, mm.gain_crossover_rad_s, "deg", "none"),
                   DelayMargin(mm.delay_margin_s, r.sample_period_s),
                   mm.closed_loop_stable ? "" : ", UNSTABLE");
    if (const ModelMargins* w = LeastDampedModel(r))
      fmt::print("  least damped closed-loop pole: damping ratio {:.3f} at {:.4g} rad/s ({}){}\n",
                 w->least_damping_ratio, w->least_damped_rad_s, w->label,
                 std::isfinite(w->least_damped_loop_peak_db)
                     ? fmt::format(", the loop gain peaking at {:+.1f} dB about it",
                                   w->least_damped_loop_peak_db)
                     : "");
    if (r.simulation_check.ran)
      fmt::print("  checked by simulation: {}\n", SimulationCheckSummary(r.simulation_check));
    fmt::print("  {} evaluations, {}\n", r.evaluations, SearchSummary(r));
    const char* which = r.feasible ? "tuned" : "last";
    if (run && r.tuned.reference.is_step() && r.tuned.tracks_reference() && !m.unsettled &&
        !m.coarse_grid)
      fmt::print("  {} loop on the scenario's step: rise time {}, settling time {}, overshoot {}\n",
                 which, Seconds(m.rise_time_s), Seconds(m.settling_time_s),
                 m.overshoot_percent ? fmt::format("{:.3f} %", *m.overshoot_percent) : "-");
    if (force && force->dwell)
      fmt::print(
          "  {} press cycle: dwell from {:.3f} s for {:.3f} s, workpiece force {:.1f} N mean, max "
          "error {:.1f} N (piston force {:.1f} N mean)\n",
          which, force->dwell->start_s, force->dwell->covered_s,
          force->dwell->mean_external_force_n, force->dwell->max_external_force_error_n,
          force->dwell->mean_piston_force_n);
    if (force && force->press)
      fmt::print("  {} press cycle: {}: {}\n", which, ToString(force->press->outcome),
                 force->press->reason);
    // The gains exactly, for a scenario file (the table rounds them).
    fmt::print("\n  [controller]\n  kind = \"{}\"\n", r.kind);
    for (const TunedGain& g : r.gains) fmt::print("  {} = {}\n", g.key, g.tuned);
  }
  if (!r.feasible) {
    std::fprintf(stderr, "hydroservo: error: tune: no feasible gains: %s%s\n",
                 TuningInfeasibility(r).c_str(), o.out.empty() ? "" : "; --out not written");
    return 1;
  }
  if (out) {
    out->Commit(ScenarioToToml(r.tuned), {{"command", "tune"}, {"scenario", o.scenario}});
    if (!o.json) fmt::print("\n  wrote {}: the scenario with the tuned controller\n", o.out);
  }
  return 0;
}

}  // namespace

void AddTuneCommand(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<TuneCliOptions>();
  CLI::App* cmd = app.add_subcommand(
      "tune",
      "tune a PD or PID, or a press cycle's force PI, on the nonlinear model (ITAE) within "
      "margins of its linearization at every operating point, the result checked by simulation "
      "(the tuned gains, and all raised by half the gain-margin floor, must not oscillate)");
  cmd->add_option("scenario", o->scenario, "scenario file (TOML); none: the built-in default");
  cmd->add_option("--loop", o->loop,
                  "position, or force: the press cycle's force PI ([controller] kind = "
                  "\"press_cycle\" against a workpiece)")
      ->capture_default_str();
  cmd->add_option("--controller", o->tuning.controller,
                  "pd or pid (position loop); default: the scenario controller's own family "
                  "(pd_* stays pd, pid_* pid; press_cycle: pd when its Ki is 0), started from "
                  "its gains");
  cmd->add_option("--min-gain-margin-db", o->tuning.min_gain_margin_db, "gain margin floor")
      ->capture_default_str();
  cmd->add_option("--min-phase-margin-deg", o->tuning.min_phase_margin_deg, "phase margin floor")
      ->capture_default_str();
  cmd->add_option("--max-evaluations", o->tuning.max_evaluations, "simulations the search may run")
      ->capture_default_str();
  cmd->add_option("--out", o->out,
                  "write the scenario with the tuned controller to this TOML file (every key "
                  "explicit; `simulate FILE` runs the tuned loop)");
  cmd->add_flag("--json", o->json, "print JSON");
  AddQuietFlag(*cmd, o->quiet);
  cmd->callback([o, &exit_code] { exit_code = Run(*o); });
}

}  // namespace hydroservo::cli
