// The cost of a supply unit: examples/press_single_rod.toml's press cycle with its constant supply
// against the same cycle fed by a pump (examples/press_with_pump.toml, with its accumulator; the
// default 18 L/min pump without one, its relief open through the dwell, V_s = 0.1 L and 20 cm^3:
// DESIGN.md 2c's stiff supply node). Thread CPU time, repeats interleaved so that the machine's
// noise hits every case alike; prints the median ratio to the constant supply. Every case runs
// with method = "auto", as a user's would, but the last three: the pump without an accumulator
// under dopri5 and bdf, what auto's choice is measured against.
//
//   hydroservo_bench_supply EXAMPLES_DIR [--repeat N]

#include <algorithm>
#include <cstring>
#include <ctime>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "io/scenario_file.h"
#include "simulation/simulator.h"

namespace hydroservo {
namespace {

double CpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

struct Case {
  std::string name;
  Scenario scenario;
  std::vector<double> seconds;
  SimulationResult last;
};

int Main(int argc, char** argv) {
  if (argc < 2) {
    fmt::print(stderr, "usage: hydroservo_bench_supply EXAMPLES_DIR [--repeat N]\n");
    return 2;
  }
  const std::string dir = argv[1];
  int repeat = 9;
  for (int i = 2; i + 1 < argc; ++i)
    if (std::strcmp(argv[i], "--repeat") == 0) repeat = std::max(1, std::atoi(argv[i + 1]));
  const std::string press = ReadScenarioText(dir + "/press_single_rod.toml");
  const auto pumped = [&](const std::string& keys) {
    return ParseScenario(press + "\n[supply]\nkind = \"pump\"\n" + keys, "bench.toml");
  };
  std::vector<Case> cases;
  cases.push_back(
      {"constant supply (press_single_rod.toml)", ParseScenario(press, "c.toml"), {}, {}});
  cases.push_back({"pump, relief, accumulator (press_with_pump.toml)",
                   LoadScenario(dir + "/press_with_pump.toml"),
                   {},
                   {}});
  cases.push_back({"18 L/min pump, no accumulator, V_s = 0.1 L", pumped(""), {}, {}});
  cases.push_back({"18 L/min pump, no accumulator, V_s = 20 cm^3",
                   pumped("supply_volume_m3 = 2e-5\n"),
                   {},
                   {}});
  cases.push_back(
      {"same, V_s = 0.1 L, dopri5 forced", pumped("[solver]\nmethod = \"dopri5\"\n"), {}, {}});
  cases.push_back({"same, V_s = 20 cm^3, dopri5 forced",
                   pumped("supply_volume_m3 = 2e-5\n[solver]\nmethod = \"dopri5\"\n"),
                   {},
                   {}});
  cases.push_back(
      {"same, V_s = 0.1 L, bdf forced", pumped("[solver]\nmethod = \"bdf\"\n"), {}, {}});
  for (int r = 0; r < repeat; ++r)
    for (Case& c : cases) {
      const double start = CpuSeconds();
      c.last = Simulate(c.scenario, {.record_signals = false});
      c.seconds.push_back(CpuSeconds() - start);
    }
  const double base_s = Median(cases.front().seconds);
  fmt::print("| case | solver | steps | CPU ms | x constant |\n|---|---|---|---|---|\n");
  for (const Case& c : cases)
    fmt::print("| {} | {} | {} | {:.1f} | {:.2f} |\n", c.name, ToString(c.last.solver.method),
               c.last.counters.steps, 1e3 * Median(c.seconds), Median(c.seconds) / base_s);
  return 0;
}

}  // namespace
}  // namespace hydroservo

int main(int argc, char** argv) { return hydroservo::Main(argc, argv); }
