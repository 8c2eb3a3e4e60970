// Cost per simulated second of stiff parameter sets against the default scenario, in one
// process, interleaved (each repeat runs the default, then every case), so that the machine's
// noise hits both alike. Prints the medians of the paired ratios: the corners (mass
// 1e-6 kg, bulk modulus 1e13 Pa), a valve natural frequency of 102,760 rad/s and, with --scan,
// every plant parameter at 1e-3 and 1e3 times its default (within its rule), reporting the worst.
// Every case runs with method = "auto", as a user's sweep does.
//
//   hydroservo_bench_stiff [--repeat N] [--scan] [--markdown]

#include <algorithm>
#include <cstring>
#include <ctime>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "model/parameters.h"
#include "simulation/simulator.h"

namespace hydroservo {
namespace {

struct Case {
  std::string name;
  Scenario scenario;
  std::vector<double> ratios;
  std::vector<double> wall_s;
  SimulationResult last;
  std::optional<std::string> refused;  // the run's error, when it cannot run
};

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

// The thread's CPU time, not the wall clock: on a machine shared with other jobs a run's wall
// time counts the others' too, and unevenly between a pair's two runs.
double CpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double TimeRun(const Scenario& s, SimulationResult& result) {
  const double start = CpuSeconds();
  result = Simulate(s, {.record_signals = false});
  return CpuSeconds() - start;
}

Case WithParameter(const ParameterInfo& info, double value) {
  Scenario s = DefaultScenario();
  std::get<PlantParameters>(s.plant).*info.member = value;
  return {fmt::format("{} = {:g} {}", info.key, value, info.unit), s, {}, {}, {}, {}};
}

std::vector<Case> Cases(bool scan) {
  std::vector<Case> cases;
  const PlantParameters defaults;
  // The two corners, and the scan's former worst (a spool 1000 times faster: auto's
  // closed-form spool).
  for (const auto& [key, value] : {std::pair{"mass_kg", 1e-6}, std::pair{"bulk_modulus_pa", 1e13},
                                   std::pair{"valve_natural_frequency_rad_s", 102760.0}})
    for (const ParameterInfo& info : ParameterTable())
      if (info.key == key) cases.push_back(WithParameter(info, value));
  if (!scan) return cases;
  for (const ParameterInfo& info : ParameterTable()) {
    const double d = defaults.*info.member;
    if (d == 0.0) continue;  // a term the default leaves out: no scale to multiply
    for (double factor : {1e-3, 1e3}) {
      const double v = std::min(d * factor, info.max_value);
      if (v == d || !info.Admits(v)) continue;
      Case c = WithParameter(info, v);
      const auto named = [&](const Case& e) { return e.name == c.name; };
      if (std::none_of(cases.begin(), cases.end(), named)) cases.push_back(std::move(c));
    }
  }
  return cases;
}

int Run(int repeat, bool scan, bool markdown) {
  const Scenario base = DefaultScenario();
  std::vector<Case> cases = Cases(scan);
  std::vector<double> base_wall_s;
  SimulationResult base_result;
  for (int r = 0; r < repeat; ++r) {
    const double b = TimeRun(base, base_result);
    base_wall_s.push_back(b);
    for (Case& c : cases) {
      if (c.refused) continue;
      try {
        const double w = TimeRun(c.scenario, c.last);
        c.wall_s.push_back(w);
        c.ratios.push_back((w / c.scenario.duration_s) / (b / base.duration_s));
      } catch (const std::exception& e) {
        c.refused = e.what();
      }
    }
  }
  const auto per_s = [](long n, const Scenario& s) {
    return static_cast<double>(n) / s.duration_s;
  };
  const Case* worst = nullptr;
  for (const Case& c : cases)
    if (!c.refused && (!worst || Median(c.ratios) > Median(worst->ratios))) worst = &c;
  if (markdown) {
    fmt::print(
        "| parameter set, 1 s simulated | solver | median CPU time | x default | steps | rhs "
        "evaluations |\n|---|---|---|---|---|---|\n");
    fmt::print("| default scenario | {} | {:.2f} ms | 1 | {:.0f} | {:.0f} |\n",
               ToString(base_result.counters.method), Median(base_wall_s) * 1e3,
               per_s(base_result.counters.steps, base),
               per_s(base_result.counters.rhs_evaluations, base));
  } else {
    fmt::print(
        "hydroservo stiff corners: {} repeats, each case interleaved with the default scenario;\n"
        "ratio = median of the paired ratios of CPU time per simulated second (goal <= 20)\n\n",
        repeat);
    fmt::print("  {:<44} {:<12} {:>10} {:>9} {:>10} {:>12} {:>9}\n", "case", "solver", "CPU ms",
               "ratio", "steps/s", "rhs/s", "stiffness");
    fmt::print("  {:<44} {:<12} {:>10.3f} {:>9} {:>10.0f} {:>12.0f} {:>9.3g}\n", "default scenario",
               ToString(base_result.counters.method), Median(base_wall_s) * 1e3, "1",
               per_s(base_result.counters.steps, base),
               per_s(base_result.counters.rhs_evaluations, base),
               base_result.solver.stiffness_index);
  }
  for (const Case& c : cases) {
    if (c.refused) {
      if (markdown)
        fmt::print("| {} | - | refused | - | - | - |\n", c.name);
      else
        fmt::print("  {:<44} refused: {}\n", c.name, *c.refused);
      continue;
    }
    const SolverCounters& k = c.last.counters;
    const std::string solver = SolverName(k.method, c.last.solver.spool_in_closed_form);
    if (markdown)
      fmt::print("| {} | {} | {:.2f} ms | {:.2f} | {:.0f} | {:.0f} |\n", c.name, solver,
                 Median(c.wall_s) * 1e3, Median(c.ratios), per_s(k.steps, c.scenario),
                 per_s(k.rhs_evaluations, c.scenario));
    else
      fmt::print("  {:<44} {:<12} {:>10.3f} {:>9.2f} {:>10.0f} {:>12.0f} {:>9.3g}\n", c.name,
                 solver, Median(c.wall_s) * 1e3, Median(c.ratios), per_s(k.steps, c.scenario),
                 per_s(k.rhs_evaluations, c.scenario), c.last.solver.stiffness_index);
  }
  if (worst && scan)
    fmt::print("{}worst case: {} at {:.2f} x the default ({})\n", markdown ? "\n" : "\n  ",
               worst->name, Median(worst->ratios),
               Median(worst->ratios) <= 20.0 ? "within the goal of 20" : "ABOVE the goal of 20");
  return 0;
}

}  // namespace
}  // namespace hydroservo

int main(int argc, char** argv) {
  int repeat = 11;
  bool scan = false, markdown = false;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--repeat") == 0 && i + 1 < argc) {
      repeat = std::max(1, std::atoi(argv[++i]));
    } else if (std::strcmp(argv[i], "--scan") == 0) {
      scan = true;
    } else if (std::strcmp(argv[i], "--markdown") == 0) {
      markdown = true;
    } else {
      fmt::print(stderr, "usage: {} [--repeat N] [--scan] [--markdown]\n", argv[0]);
      return 2;
    }
  }
  return hydroservo::Run(repeat, scan, markdown);
}
