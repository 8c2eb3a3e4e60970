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

int Run(const BenchOptions& o) {
  const Scenario s = o.scenario.empty() ? DefaultScenario() : LoadScenario(o.scenario);
  std::vector<double> wall_s;
  SolverCounters counters;
  for (int i = 0; i < o.repeat; ++i) {
    const auto start = std::chrono::steady_clock::now();
    counters = Simulate(s, /*record_signals=*/false).counters;
    wall_s.push_back(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  std::sort(wall_s.begin(), wall_s.end());
  const double median_s = wall_s[wall_s.size() / 2];
  nlohmann::ordered_json j{
      {"scenario", o.scenario.empty() ? "default" : o.scenario},
      {"repeat", o.repeat},
      {"median_wall_s", median_s},
      {"simulated_s_per_wall_s", s.duration_s / median_s},
      {"rhs_evals_per_simulated_s", static_cast<double>(counters.rhs_evaluations) / s.duration_s},
      {"steps_per_simulated_s", static_cast<double>(counters.steps) / s.duration_s},
      {"min_wall_s", wall_s.front()},
      {"max_wall_s", wall_s.back()}};
  if (o.json) {
    std::puts(j.dump(2).c_str());
    return 0;
  }
  fmt::print("hydroservo bench: {} ({} runs of {:g} s simulated, signals not recorded)\n",
             o.scenario.empty() ? "built-in default scenario" : o.scenario, o.repeat, s.duration_s);
  fmt::print("  median wall time per run      {:.3f} ms (min {:.3f}, max {:.3f})\n", median_s * 1e3,
             wall_s.front() * 1e3, wall_s.back() * 1e3);
  fmt::print("  simulated s per wall s        {:.0f}\n", s.duration_s / median_s);
  fmt::print("  rhs evaluations per sim. s    {:.0f}\n",
             static_cast<double>(counters.rhs_evaluations) / s.duration_s);
  fmt::print("  steps per simulated s         {:.0f}\n",
             static_cast<double>(counters.steps) / s.duration_s);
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
