// Where a sweep's time goes (issue 14): a Monte Carlo study of the default scenario (mass and bulk
// modulus drawn about their nominal values) timed in stages, each against the plain loop that only
// simulates the same runs, one after another, in this process:
//   simulate loop      Simulate() on scenarios made beforehand: the floor of one core
//   + scenario, metrics the same runs as a sweep makes them: each scenario from the TOML with its
//                      draws, and its metrics
//   RunSweep, J jobs   the library's sweep with its rows formatted as CSV, on 1 and 2 threads
//   CLI ...            `hydroservo sweep` as a user runs it (process start, CSV file, manifest and,
//                      with the default --plot summary, the figure), when --hydroservo is given
// Each stage prints its median wall time over the repeats, runs/s, its CPU time (this process's
// and its children's) and that CPU time relative to the simulate loop's: on a shared machine the
// wall time says what else ran, the CPU time what the stage costs.
//
//   hydroservo_bench_sweep [--runs N] [--repeats R] [--hydroservo PATH] [--markdown]

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>

#include "io/scenario_override.h"
#include "io/toml_reader.h"
#include "simulation/metrics.h"
#include "simulation/simulator.h"
#include "study/sweep.h"

namespace {

using namespace hydroservo;

// CPU seconds of this process and of its waited-for children (the CLI stages), user and system.
double CpuSeconds() {
  double total = 0.0;
  for (int who : {RUSAGE_SELF, RUSAGE_CHILDREN}) {
    rusage u{};
    getrusage(who, &u);
    total += static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
             1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
  }
  return total;
}

struct Stage {
  std::string name;
  double wall_s, cpu_s;  ///< medians over the repeats
};

// Wall time and CPU time beside it: on a shared machine the second is what the stage costs.
Stage Measure(const std::string& name, int repeats, const std::function<void()>& run) {
  std::vector<double> wall, cpu;
  for (int i = 0; i < repeats; ++i) {
    const auto start = std::chrono::steady_clock::now();
    const double cpu_start = CpuSeconds();
    run();
    cpu.push_back(CpuSeconds() - cpu_start);
    wall.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  std::sort(wall.begin(), wall.end());
  std::sort(cpu.begin(), cpu.end());
  return {name, wall[wall.size() / 2], cpu[cpu.size() / 2]};
}

}  // namespace

int main(int argc, char** argv) {
  long runs = 10000;
  int repeats = 3;
  std::string hydroservo;
  bool markdown = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--runs" && i + 1 < argc) {
      runs = std::max(1L, std::atol(argv[++i]));
    } else if (a == "--repeats" && i + 1 < argc) {
      repeats = std::max(1, std::atoi(argv[++i]));
    } else if (a == "--hydroservo" && i + 1 < argc) {
      hydroservo = argv[++i];
    } else if (a == "--markdown") {
      markdown = true;
    } else {
      std::fprintf(stderr, "usage: %s [--runs N] [--repeats R] [--hydroservo PATH] [--markdown]\n",
                   argv[0]);
      return 2;
    }
  }
  const std::string file = "default scenario";
  const toml::table base = ParseToml("", file);
  SweepOptions o;
  o.monte_carlo = static_cast<int>(runs);
  o.seed = 1;
  o.spreads = {{"plant.mass_kg", 0.1}, {"plant.bulk_modulus_pa", 0.1}};
  const SweepPlan plan(base, file, o);
  std::vector<Scenario> scenarios;
  for (long i = 0; i < runs; ++i)
    scenarios.push_back(OverrideScenario(base, file, plan.Run(i).values));

  std::vector<Stage> stages;
  long steps = 0;
  stages.push_back(Measure("simulate loop (1 core)", repeats, [&] {
    steps = 0;
    for (const Scenario& s : scenarios) steps += Simulate(s).counters.steps;
  }));
  stages.push_back(Measure("+ scenario from TOML, metrics (1 core)", repeats, [&] {
    for (long i = 0; i < runs; ++i) {
      const Scenario s = OverrideScenario(base, file, plan.Run(i).values);
      const SimulationResult r = Simulate(s);
      ComputeMetrics(r.signals, s.reference, s.tracks_reference());
    }
  }));
  for (int jobs : {1, 2}) {
    SweepOptions oj = o;
    oj.jobs = jobs;
    stages.push_back(Measure(fmt::format("RunSweep, CSV rows, {} job(s)", jobs), repeats, [&] {
      std::string table = SweepHeader(plan.keys());
      RunSweep(base, file, plan, oj, [&](SweepRow& row) { table += SweepRowCsv(row); });
    }));
  }
  if (!hydroservo.empty()) {
    char dir_template[] = "/tmp/hydroservo_bench_sweep_XXXXXX";
    const char* dir = mkdtemp(dir_template);
    if (dir == nullptr) {
      std::perror("mkdtemp");
      return 1;
    }
    const std::string study = fmt::format(
        "'{}' sweep --monte-carlo {} --seed 1 --spread plant.mass_kg=0.1 --spread "
        "plant.bulk_modulus_pa=0.1 --out '{}/out'",
        hydroservo, runs, dir);
    for (const auto& [jobs, plot] :
         std::vector<std::pair<int, std::string>>{{1, "none"}, {2, "none"}, {2, "summary"}}) {
      const std::string command =
          fmt::format("{} --jobs {} --plot {} >/dev/null", study, jobs, plot);
      bool ok = true;
      stages.push_back(Measure(fmt::format("CLI, {} job(s), --plot {}", jobs, plot), repeats,
                               [&] { ok = ok && std::system(command.c_str()) == 0; }));
      if (!ok) {
        std::fprintf(stderr, "failed: %s\n", command.c_str());
        return 1;
      }
    }
    std::filesystem::remove_all(dir);
  }

  // Ratios of CPU time: what each stage costs beyond the simulation, whatever else runs.
  const double base_cpu_s = stages.front().cpu_s;
  const unsigned cores = std::thread::hardware_concurrency();
  if (markdown) {
    std::printf(
        "Monte Carlo of %ld runs of the default scenario (mass and bulk modulus drawn with 10 %% "
        "spread), median of %d, on %u cores:\n\n| stage | wall (s) | runs/s (wall) | CPU (s) | "
        "CPU vs the simulate loop |\n|---|---|---|---|---|\n",
        runs, repeats, cores);
    for (const Stage& st : stages)
      std::printf("| %s | %.3f | %.0f | %.3f | %.2f |\n", st.name.c_str(), st.wall_s,
                  runs / st.wall_s, st.cpu_s, st.cpu_s / base_cpu_s);
  } else {
    std::printf(
        "sweep of %ld Monte Carlo runs (%.0f solver steps per run), median of %d, %u cores\n", runs,
        static_cast<double>(steps) / runs, repeats, cores);
    std::printf("  %-42s %10s %12s %10s %s\n", "stage", "wall", "runs/s", "CPU",
                "CPU vs simulate loop");
    for (const Stage& st : stages)
      std::printf("  %-42s %8.3f s %12.0f %8.3f s %6.2fx\n", st.name.c_str(), st.wall_s,
                  runs / st.wall_s, st.cpu_s, st.cpu_s / base_cpu_s);
  }
  return 0;
}
