#include <algorithm>
#include <chrono>
#include <cstdio>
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
};

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

double TimeRun(const Scenario& s, SolverCounters& counters, SolverChoice* choice = nullptr) {
  const auto start = std::chrono::steady_clock::now();
  const SimulationResult r = Simulate(s, /*record_signals=*/false);
  counters = r.counters;
  if (choice) *choice = r.solver;
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

int Run(const BenchOptions& o) {
  const Scenario s = o.scenario.empty() ? DefaultScenario() : LoadScenario(o.scenario);
  const Scenario baseline = DefaultScenario();
  // A scenario's runs alternate with the default's, so that the machine's noise hits both alike;
  // the ratio is of the cost per simulated second, pair by pair.
  std::vector<double> wall_s, ratio;
  SolverCounters counters, baseline_counters;
  SolverChoice choice;
  for (int i = 0; i < o.repeat; ++i) {
    wall_s.push_back(TimeRun(s, counters, &choice));
    if (o.scenario.empty()) continue;
    const double base_s = TimeRun(baseline, baseline_counters);
    ratio.push_back((wall_s.back() / s.duration_s) / (base_s / baseline.duration_s));
  }
  const double median_s = Median(wall_s);
  std::sort(wall_s.begin(), wall_s.end());
  nlohmann::ordered_json j{
      {"scenario", o.scenario.empty() ? "default" : o.scenario},
      {"repeat", o.repeat},
      {"median_wall_s", median_s},
      {"simulated_s_per_wall_s", s.duration_s / median_s},
      {"rhs_evals_per_simulated_s", static_cast<double>(counters.rhs_evaluations) / s.duration_s},
      {"steps_per_simulated_s", static_cast<double>(counters.steps) / s.duration_s},
      {"min_wall_s", wall_s.front()},
      {"max_wall_s", wall_s.back()},
      {"solver",
       {{"method", ToString(counters.method)},
        {"requested", ToString(choice.requested)},
        {"stiffness_index", choice.stiffness_index}}}};
  if (!ratio.empty()) j["cost_per_simulated_s_vs_default"] = Median(ratio);
  if (o.json) {
    std::puts(j.dump(2).c_str());
    return 0;
  }
  fmt::print("hydroservo bench: {} ({} runs of {:g} s simulated, signals not recorded)\n",
             o.scenario.empty() ? "built-in default scenario" : o.scenario, o.repeat, s.duration_s);
  fmt::print("  median wall time per run      {:.3f} ms (min {:.3f}, max {:.3f})\n", median_s * 1e3,
             wall_s.front() * 1e3, wall_s.back() * 1e3);
  fmt::print("  solver                        {}\n", Explain(choice));
  fmt::print("  simulated s per wall s        {:.0f}\n", s.duration_s / median_s);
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
  cmd->callback([o, &exit_code] { exit_code = Run(*o); });
}

}  // namespace hydroservo::cli
