#include <algorithm>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "io/scenario_file.h"
#include "simulation/simulator.h"

namespace hydroservo::cli {
namespace {

struct BenchOptions {
  std::string scenario;
  int repeat = 51;
  bool json = false;
  bool markdown = false;
};

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// The processor's name from /proc/cpuinfo, so that a speed figure says where it was measured.
std::string CpuName() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) != 0) continue;
    const auto colon = line.find(':');
    if (colon == std::string::npos || colon + 2 > line.size()) break;
    return line.substr(colon + 2);
  }
  return "an unnamed CPU";
}

// This thread's CPU time (s): on a shared machine a run descheduled halfway inflates its wall
// time, and a long run is descheduled more often than a short one, which would bias the ratio.
double ThreadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double TimeRun(const Scenario& s, SolverCounters& counters, SolverChoice* choice = nullptr) {
  const double start = ThreadCpuSeconds();
  const SimulationResult r = Simulate(s, {.record_signals = false});
  counters = r.counters;
  if (choice) *choice = r.solver;
  return ThreadCpuSeconds() - start;
}

int Run(const BenchOptions& o) {
  const Scenario s = o.scenario.empty() ? DefaultScenario() : LoadScenario(o.scenario);
  const Scenario baseline = DefaultScenario();
  // A scenario's runs alternate with the default's, so that the machine's noise hits both alike;
  // the ratio is of the cost per simulated second, pair by pair.
  std::vector<double> cpu_s, baseline_s, ratio;
  SolverCounters counters, baseline_counters;
  SolverChoice choice;
  for (int i = 0; i < o.repeat; ++i) {
    cpu_s.push_back(TimeRun(s, counters, &choice));
    if (o.scenario.empty()) continue;
    const double base_s = TimeRun(baseline, baseline_counters);
    baseline_s.push_back(base_s);
    ratio.push_back((cpu_s.back() / s.duration_s) / (base_s / baseline.duration_s));
  }
  const double median_s = Median(cpu_s);
  std::sort(cpu_s.begin(), cpu_s.end());
  nlohmann::ordered_json j{
      {"scenario", o.scenario.empty() ? "default" : o.scenario},
      {"repeat", o.repeat},
      {"median_cpu_s", median_s},
      {"simulated_s_per_cpu_s", s.duration_s / median_s},
      {"rhs_evals_per_simulated_s", static_cast<double>(counters.rhs_evaluations) / s.duration_s},
      {"steps_per_simulated_s", static_cast<double>(counters.steps) / s.duration_s},
      {"min_cpu_s", cpu_s.front()},
      {"max_cpu_s", cpu_s.back()},
      {"solver",
       {{"method", ToString(counters.method)},
        {"requested", ToString(choice.requested)},
        {"stiffness_index", choice.stiffness_index},
        {"spool_in_closed_form", counters.spool_in_closed_form}}}};
  if (!ratio.empty()) j["cost_per_simulated_s_vs_default"] = Median(ratio);
  if (o.json) {
    std::puts(j.dump(2).c_str());
    return 0;
  }
  if (o.markdown) {
    // A table for the README's speed section (scripts/update-speed.sh).
    fmt::print("`hydroservo bench {}--repeat {}` on {}{}:\n\n",
               o.scenario.empty() ? "" : o.scenario + " ", o.repeat, CpuName(),
               o.scenario.empty() ? "" : ", its runs interleaved with the default scenario's");
    fmt::print(
        "| scenario | CPU time per simulated s | steps per simulated s | rhs evaluations per "
        "simulated s | cost per simulated s vs the default |\n|---|---|---|---|---|\n");
    const auto row = [](const std::string& name, double cpu_per_s, const SolverCounters& c,
                        double duration_s, const std::string& versus) {
      fmt::print("| {} | {:.3f} ms | {:.0f} | {:.0f} | {} |\n", name, cpu_per_s * 1e3,
                 static_cast<double>(c.steps) / duration_s,
                 static_cast<double>(c.rhs_evaluations) / duration_s, versus);
    };
    row(o.scenario.empty() ? "default" : "`" + o.scenario + "`", median_s / s.duration_s, counters,
        s.duration_s, ratio.empty() ? "1" : fmt::format("**{:.2f}**", Median(ratio)));
    if (!ratio.empty())
      row("default", Median(baseline_s) / baseline.duration_s, baseline_counters,
          baseline.duration_s, "1");
    return 0;
  }
  fmt::print("hydroservo bench: {} ({} runs of {:g} s simulated, signals not recorded)\n",
             o.scenario.empty() ? "built-in default scenario" : o.scenario, o.repeat, s.duration_s);
  fmt::print("  median CPU time per run       {:.3f} ms (min {:.3f}, max {:.3f})\n", median_s * 1e3,
             cpu_s.front() * 1e3, cpu_s.back() * 1e3);
  fmt::print("  solver                        {}\n", Explain(choice));
  fmt::print("  simulated s per CPU s         {:.0f}\n", s.duration_s / median_s);
  fmt::print("  rhs evaluations per sim. s    {:.0f}\n",
             static_cast<double>(counters.rhs_evaluations) / s.duration_s);
  fmt::print("  steps per simulated s         {:.0f}\n",
             static_cast<double>(counters.steps) / s.duration_s);
  if (!ratio.empty())
    fmt::print(
        "  cost per simulated s          {:.2f} x the default scenario's (median of {} "
        "interleaved pairs)\n",
        Median(ratio), ratio.size());
  return 0;
}

}  // namespace

void AddBenchCommand(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<BenchOptions>();
  CLI::App* cmd = app.add_subcommand("bench", "time a scenario in this process (median of N runs)");
  cmd->add_option("scenario", o->scenario, "scenario file (TOML); none: the built-in default");
  cmd->add_option("--repeat", o->repeat, "number of runs")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  cmd->add_flag("--json", o->json, "print JSON");
  cmd->add_flag("--markdown", o->markdown,
                "print one Markdown table row (scenario, CPU time per simulated s, steps and rhs "
                "evaluations per simulated s, cost vs the default)")
      ->excludes("--json");
  cmd->callback([o, &exit_code] { exit_code = Run(*o); });
}

}  // namespace hydroservo::cli
