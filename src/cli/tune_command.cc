#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "io/atomic_file.h"
#include "io/metrics_json.h"
#include "io/scenario_file.h"
#include "io/scenario_toml.h"
#include "simulation/metrics.h"
#include "study/tuning.h"

namespace hydroservo::cli {
namespace {

struct TuneCliOptions {
  std::string scenario;
  TuningOptions tuning;
  std::string out;  ///< the tuned scenario's file; empty: none
  bool json = false;
};

nlohmann::ordered_json NumberOrNull(double v) {
  return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
}

// "8.99 dB at 171 rad/s", or why there is none.
std::string Margin(double margin, double at_rad_s, const char* unit, const char* none) {
  if (!std::isfinite(margin)) return none;
  return fmt::format("{:.2f} {} at {:.4g} rad/s", margin, unit, at_rad_s);
}

std::string Seconds(const std::optional<double>& v) {
  return v ? fmt::format("{:.4f} s", *v) : std::string("-");
}

int Run(const TuneCliOptions& o) {
  const Scenario base = o.scenario.empty() ? DefaultScenario() : LoadScenario(o.scenario);
  // A base the file cannot hold is refused before the search, not after it.
  if (!o.out.empty()) ScenarioToToml(base);
  const TuningResult r = Tune(base, o.tuning);
  const bool pid = o.tuning.controller == "pid";
  const char* kind = pid ? "pid_microcontroller" : "pd_microcontroller";
  // The tuned loop as `simulate` runs it: the base's reference with the tuned controller.
  const SimulationResult run = Simulate(r.tuned);
  const RunMetrics m = ComputeMetrics(run.signals, r.tuned.reference, r.tuned.tracks_reference());
  if (o.json) {
    // The keys of `kind`, each gain the run used: the [controller] table's own.
    nlohmann::ordered_json j{
        {"controller", o.tuning.controller}, {"kind", kind}, {"kp_v_per_m", r.kp_v_per_m}};
    if (pid) j["ki_v_per_m_s"] = r.ki_v_per_m_s;
    j["kd_v_s_per_m"] = r.kd_v_s_per_m;
    if (pid) j["velocity_feedforward_v_s_per_m"] = r.velocity_feedforward_v_s_per_m;
    j.update(nlohmann::ordered_json{
        {"objective", r.objective},
        {"initial_objective", r.initial_objective},
        {"feasible", r.feasible},
        {"infeasibility",
         r.feasible ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(r.infeasibility)},
        {"closed_loop_stable", r.closed_loop_stable},
        {"gain_margin_db", NumberOrNull(r.gain_margin_db)},
        {"phase_crossover_rad_s", NumberOrNull(r.phase_crossover_rad_s)},
        {"phase_margin_deg", NumberOrNull(r.phase_margin_deg)},
        {"gain_crossover_rad_s", NumberOrNull(r.gain_crossover_rad_s)},
        {"evaluations", r.evaluations},
        {"message", r.message},
        {"metrics", MetricsToJson(m, run.counters, run.counters.method)}});
    std::puts(j.dump(2).c_str());
  } else {
    fmt::print(
        "hydroservo tune: [controller] kind = \"{}\" ({}), minimizing ITAE of the scenario's "
        "reference and the press stroke (each over the starting design's),\n  subject to gain "
        "margin >= {:g} dB and phase margin >= {:g} deg of the linearized loop\n\n",
        kind,
        pid ? "Kp, Ki and Kd tuned, the velocity feedforward 1/K_v kept from the design"
            : "Kp and Kd; the kind has no integral and no feedforward",
        o.tuning.min_gain_margin_db, o.tuning.min_phase_margin_deg);
    fmt::print("  {:<34} {:>12} {:>12}\n", "", "start", r.feasible ? "tuned" : "last (fails)");
    const auto row = [](const char* name, double start, double tuned) {
      fmt::print("  {:<34} {:>12.5g} {:>12.5g}\n", name, start, tuned);
    };
    row("kp_v_per_m (V/m)", r.initial_kp, r.kp_v_per_m);
    if (pid) row("ki_v_per_m_s (V/(m s))", r.initial_ki, r.ki_v_per_m_s);
    row("kd_v_s_per_m (V s/m)", r.initial_kd, r.kd_v_s_per_m);
    if (pid)
      row("velocity_feedforward_v_s_per_m", r.velocity_feedforward_v_s_per_m,
          r.velocity_feedforward_v_s_per_m);
    fmt::print("  {:<34} {:>12.4f} {:>12.4f}\n", "objective", r.initial_objective, r.objective);
    fmt::print(
        "\n  margins of the {} loop: gain {}, phase {}{}\n  {} evaluations, {}\n",
        r.feasible ? "tuned" : "last",
        Margin(r.gain_margin_db, r.phase_crossover_rad_s, "dB", "infinite (no phase crossover)"),
        Margin(r.phase_margin_deg, r.gain_crossover_rad_s, "deg", "none (no gain crossover)"),
        r.closed_loop_stable ? "" : "; the closed loop is UNSTABLE", r.evaluations, r.message);
    if (r.tuned.reference.is_step() && r.tuned.tracks_reference() && !m.unsettled && !m.coarse_grid)
      fmt::print("  {} loop on the scenario's step: rise time {}, settling time {}, overshoot {}\n",
                 r.feasible ? "tuned" : "last", Seconds(m.rise_time_s), Seconds(m.settling_time_s),
                 m.overshoot_percent ? fmt::format("{:.3f} %", *m.overshoot_percent) : "-");
    // The gains exactly, for a scenario file (the table rounds them).
    fmt::print("\n  [controller]\n  kind = \"{}\"\n  kp_v_per_m = {}\n", kind, r.kp_v_per_m);
    if (pid) fmt::print("  ki_v_per_m_s = {}\n", r.ki_v_per_m_s);
    fmt::print("  kd_v_s_per_m = {}\n", r.kd_v_s_per_m);
    if (pid)
      fmt::print("  velocity_feedforward_v_s_per_m = {}\n", r.velocity_feedforward_v_s_per_m);
  }
  if (!r.feasible) {
    std::fprintf(stderr, "hydroservo: error: tune: no feasible gains: %s%s\n",
                 r.infeasibility.c_str(), o.out.empty() ? "" : "; --out not written");
    return 1;
  }
  if (!o.out.empty()) {
    WriteFileAtomically(o.out, ScenarioToToml(r.tuned));
    if (!o.json) fmt::print("\n  wrote {}: the scenario with the tuned controller\n", o.out);
  }
  return 0;
}

}  // namespace

void AddTuneCommand(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<TuneCliOptions>();
  CLI::App* cmd = app.add_subcommand(
      "tune", "tune a PD or PID on the nonlinear model (ITAE) within margins of its linearization");
  cmd->add_option("scenario", o->scenario, "scenario file (TOML); none: the built-in default");
  cmd->add_option("--controller", o->tuning.controller, "pd or pid")->capture_default_str();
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
  cmd->callback([o, &exit_code] { exit_code = Run(*o); });
}

}  // namespace hydroservo::cli
