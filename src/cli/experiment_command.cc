#include <cmath>
#include <complex>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "cli/coefficients.h"
#include "cli/commands.h"
#include "identification/frf_estimate.h"
#include "io/output_folder.h"
#include "io/record_csv.h"
#include "io/record_from_signals.h"
#include "io/run_manifest.h"
#include "io/scenario_file.h"
#include "io/streamed_run.h"
#include "model/plant_kinds.h"
#include "model/signal_names.h"
#include "simulation/end_stop_contacts.h"
#include "simulation/experiment.h"
#include "simulation/result_warnings.h"

namespace hydroservo::cli {
namespace {

struct ExperimentCliOptions {
  std::string scenario;
  std::string freqs_hz = "1:6:11";
  std::string freqs_start_step_stop;  ///< the old --freqs START:STEP:STOP
  std::string signal = "sine";
  std::string out = "hydroservo-experiment";
  bool duration_given = false;  ///< --duration-s on the command line
  ExperimentOptions experiment;
};

int Run(ExperimentCliOptions o) {
  const Scenario base = o.scenario.empty() ? DefaultScenario() : LoadScenario(o.scenario);
  if (!o.freqs_start_step_stop.empty()) {
    // The old option, kept working for scripts that have it: its START:STEP:STOP cannot be
    // given to --freqs-hz, whose LO:HI:N reads the same three numbers differently.
    o.experiment.frequencies_hz = ParseRange("--freqs", o.freqs_start_step_stop);
    fmt::print(stderr,
               "hydroservo: warning: --freqs START:STEP:STOP is the old form; write --freqs-hz {} "
               "(LO:HI:N, in Hz, as every range)\n",
               StartStepStopAsGrid(o.freqs_start_step_stop));
  } else {
    o.experiment.frequencies_hz = ParseGrid("--freqs-hz", o.freqs_hz);
  }
  if (o.signal == "sine") {
    o.experiment.kind = ExcitationKind::kSine;
  } else if (o.signal == "multisine") {
    o.experiment.kind = ExcitationKind::kMultisine;
  } else if (o.signal == "chirp") {
    o.experiment.kind = ExcitationKind::kChirp;
  } else {
    throw std::invalid_argument(
        fmt::format("--signal {}: unknown; allowed: sine, multisine, chirp", o.signal));
  }
  if (o.duration_given && o.experiment.kind != ExcitationKind::kChirp)
    throw std::invalid_argument(fmt::format(
        "--duration-s sets a chirp's length; a {} run lasts --settle-s plus --periods periods of "
        "its lowest frequency",
        o.signal));
  const std::vector<ExperimentRun> runs = PlanExperiment(base, o.experiment);
  // Every run first, then the files' commit: a run that fails leaves the folder as it was. The
  // folder is held from before the runs: a second experiment into it is refused at once. Each
  // record streams to its file's temporary as its run makes the rows (removed when a run fails);
  // memory keeps the columns the warnings and the sine fits read.
  const OutputFolder folder(o.out, "experiment");
  RunFiles files(folder.dir());
  std::vector<SimulationResult> results;
  for (const ExperimentRun& run : runs)
    results.push_back(
        SimulateStreamed(run.scenario, files.Add(run.name + ".csv"), {}, {RecordColumns{}.input}));
  // A record that ran into an end stop, or drifted far in open loop, is no small-signal test of
  // the plant: identify would fit it as one (a new user's single-rod chirp hit the stop, and the
  // fit came out with a negative gain at 92 %).
  const double half_stroke_m = RangesOf(base.plant).half_stroke_m;
  std::vector<std::string> at_end_stop;
  std::vector<bool> hit_stop(runs.size(), false);
  for (std::size_t i = 0; i < runs.size(); ++i) {
    hit_stop[i] = !EndStopContacts(results[i].signals, half_stroke_m).empty();
    if (hit_stop[i]) at_end_stop.push_back(runs[i].name);
    for (const std::string& w : ResultWarnings(runs[i].scenario, results[i]))
      std::fprintf(stderr, "hydroservo: warning: experiment %s: %s\n", runs[i].name.c_str(),
                   w.c_str());
    const auto x = results[i].signals.Column(signal_name::kPositionM);
    const double drift_m = x.back() - x.front();
    if (o.experiment.hold_kp_v_per_m == 0.0 && std::abs(drift_m) > 0.1 * half_stroke_m)
      std::fprintf(stderr,
                   "hydroservo: warning: experiment %s: the piston drifted %+.4g mm in open loop "
                   "(%.0f %% of the half stroke): a record far from its operating point; "
                   "--hold-kp holds the position with a weak P loop\n",
                   runs[i].name.c_str(), 1e3 * drift_m, 100.0 * std::abs(drift_m) / half_stroke_m);
  }
  fmt::print("hydroservo experiment: {} on {} ({} V, {}), files in {}\n", o.signal,
             o.scenario.empty() ? "the built-in default plant" : o.scenario,
             o.experiment.amplitude_v,
             o.experiment.hold_kp_v_per_m > 0
                 ? fmt::format("position held by Kp = {:g} V/m", o.experiment.hold_kp_v_per_m)
                 : std::string("open loop"),
             o.out);
  if (o.experiment.kind == ExcitationKind::kSine)
    fmt::print("  {:>8} {:>14} {:>12} {:>14}  {}\n", "f (Hz)", "|G| (m/V, dB)", "phase (deg)",
               "distortion %", "file");
  files.Commit({{"command", "experiment"},
                {"scenario", o.scenario.empty() ? "the built-in default plant" : o.scenario},
                {"signal", o.signal}});
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const std::string file = (std::filesystem::path(o.out) / (runs[i].name + ".csv")).string();
    if (o.experiment.kind != ExcitationKind::kSine) {
      fmt::print("  wrote {} ({} rows)\n", file, results[i].signals.size());
      continue;
    }
    // A gain read from a record clipped by an end stop is the stop's, not the plant's: refused.
    if (hit_stop[i]) {
      fmt::print("  {:>8.4g} {:>14} {:>12} {:>14}  {}\n", runs[i].frequency_hz, "end stop", "-",
                 "-", file);
      continue;
    }
    const IoRecord r = RecordFromSignals(file, results[i].signals);
    const FrfPoint p = EstimateAt(r, runs[i].frequency_hz, o.experiment.settle_s);
    const Linearity lin = AnalyzeLinearity(r, {runs[i].frequency_hz}, o.experiment.settle_s);
    fmt::print("  {:>8.4g} {:>14.5g} {:>12.5g} {:>14.3g}  {}\n", runs[i].frequency_hz,
               20 * std::log10(std::abs(p.response)), std::arg(p.response) * 180 / M_PI,
               lin.defined ? lin.distortion_percent : std::nan(""), file);
  }
  if (at_end_stop.empty()) return 0;
  fmt::print(stderr,
             "hydroservo: experiment: no response given for {} run(s) that hit an end stop ({}): "
             "lower --amplitude, raise the frequency or use --hold-kp; the records are written\n",
             at_end_stop.size(), fmt::join(at_end_stop, ", "));
  return 2;
}

}  // namespace

void AddExperimentCommand(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<ExperimentCliOptions>();
  CLI::App* cmd = app.add_subcommand(
      "experiment", "run identification experiments (sine tests, multisine, chirp) on the model");
  cmd->add_option("scenario", o->scenario,
                  "scenario file whose plant is tested (default built-in)");
  cmd->add_option("--freqs-hz", o->freqs_hz,
                  "excitation frequencies (Hz): LO:HI:N, N from LO to HI, or a list F1,F2,...; "
                  "a multisine or chirp spans the lowest to the highest")
      ->capture_default_str();
  cmd->add_option("--freqs", o->freqs_start_step_stop,
                  "the old form START:STEP:STOP (Hz); write --freqs-hz LO:HI:N")
      ->group("")
      ->excludes("--freqs-hz");
  cmd->add_option("--signal", o->signal, "sine (one run per frequency), multisine or chirp")
      ->capture_default_str();
  cmd->add_option("--amplitude", o->experiment.amplitude_v,
                  "command amplitude (V), at most the valve's maximum command (10 V)")
      ->capture_default_str();
  cmd->add_option("--periods", o->experiment.periods, "measured periods after the transient")
      ->capture_default_str();
  cmd->add_option("--settle-s", o->experiment.settle_s, "transient before the measured periods (s)")
      ->capture_default_str();
  cmd->add_option("--duration-s", o->experiment.chirp_duration_s, "chirp duration (s)")
      ->capture_default_str();
  cmd->add_option("--hold-kp", o->experiment.hold_kp_v_per_m,
                  "close a low-gain position loop u = excitation - Kp x (V/m); 0: open loop");
  cmd->add_option("--out", o->out, "output folder")->capture_default_str();
  cmd->callback([o, cmd, &exit_code] {
    o->duration_given = cmd->count("--duration-s") > 0;
    exit_code = Run(*o);
  });
}

}  // namespace hydroservo::cli
