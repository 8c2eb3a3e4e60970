// Where a sweep's time goes (issue 14): a Monte Carlo study of the default scenario (mass and bulk
// modulus drawn about their nominal values) timed in stages, each against the plain loop that only
// simulates the same runs, one after another, in this process:
//   simulate loop      Simulate() on scenarios made beforehand: the floor of one core
//   + scenario, metrics the same runs as a sweep makes them: each scenario from the TOML with its
//                      draws, and its metrics
//   RunSweep, J jobs   the library's sweep with its rows formatted as CSV, on 1 and 2 threads
//   CLI ...            `hydroservo sweep` as a user runs it (process start, CSV file, manifest and,
//                      with the default --plot summary, the figure), when --hydroservo is given
// Each stage prints its median wall time over the repeats, runs/s and its speed relative to the
// simulate loop (on one core: 2 jobs can reach 2x).
//
//   hydroservo_bench_sweep [--runs N] [--repeats R] [--hydroservo PATH] [--markdown]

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

double MedianSeconds(int repeats, const std::function<void()>& run) {
  std::vector<double> s;
  for (int i = 0; i < repeats; ++i) {
    const auto start = std::chrono::steady_clock::now();
    run();
    s.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  std::sort(s.begin(), s.end());
  return s[s.size() / 2];
}

struct Stage {
  std::string name;
  double seconds;
};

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
  stages.push_back({"simulate loop (1 core)", MedianSeconds(repeats, [&] {
                      steps = 0;
                      for (const Scenario& s : scenarios) steps += Simulate(s).counters.steps;
                    })});
  stages.push_back({"+ scenario from TOML, metrics (1 core)", MedianSeconds(repeats, [&] {
                      for (long i = 0; i < runs; ++i) {
                        const Scenario s = OverrideScenario(base, file, plan.Run(i).values);
                        const SimulationResult r = Simulate(s);
                        ComputeMetrics(r.signals, s.reference, s.tracks_reference());
                      }
                    })});
  for (int jobs : {1, 2}) {
    SweepOptions oj = o;
    oj.jobs = jobs;
    stages.push_back(
        {fmt::format("RunSweep, CSV rows, {} job(s)", jobs), MedianSeconds(repeats, [&] {
           std::string table = SweepHeader(plan.keys());
           RunSweep(base, file, plan, oj, [&](SweepRow& row) { table += SweepRowCsv(row); });
         })});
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
      const double s =
          MedianSeconds(repeats, [&] { ok = ok && std::system(command.c_str()) == 0; });
      if (!ok) {
        std::fprintf(stderr, "failed: %s\n", command.c_str());
        return 1;
      }
      stages.push_back({fmt::format("CLI, {} job(s), --plot {}", jobs, plot), s});
    }
    std::filesystem::remove_all(dir);
  }

  const double base_s = stages.front().seconds;
  const unsigned cores = std::thread::hardware_concurrency();
  if (markdown) {
    std::printf(
        "Monte Carlo of %ld runs of the default scenario (mass and bulk modulus drawn with 10 %% "
        "spread), "
        "median of %d, on %u cores:\n\n| stage | wall (s) | runs/s | speed vs the simulate "
        "loop |\n|---|---|---|---|\n",
        runs, repeats, cores);
    for (const Stage& st : stages)
      std::printf("| %s | %.3f | %.0f | %.2f |\n", st.name.c_str(), st.seconds, runs / st.seconds,
                  base_s / st.seconds);
  } else {
    std::printf(
        "sweep of %ld Monte Carlo runs (%.0f solver steps per run), median of %d, %u cores\n", runs,
        static_cast<double>(steps) / runs, repeats, cores);
    for (const Stage& st : stages)
      std::printf("  %-42s %8.3f s %9.0f runs/s %6.2fx\n", st.name.c_str(), st.seconds,
                  runs / st.seconds, base_s / st.seconds);
  }
  return 0;
}
