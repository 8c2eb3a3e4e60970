// Identification speed on a long record (issue 15): a 31 s closed-loop step of the paper's loop at
// 1 kHz (31,001 samples; continuous PD, no Coulomb friction, 1 mm), fitted with three poles from
// reference to position by the time-domain path, as `identify --order 3` does. Prints the median
// wall and CPU time of the repeats and the fitted poles (the same every repeat: the fit is
// deterministic).
//
//   hydroservo_bench_identify [repeats]

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <vector>

#include "identification/identify.h"
#include "simulation/simulator.h"

int main(int argc, char** argv) {
  using namespace hydroservo;
  const int repeats = argc > 1 ? std::max(1, std::atoi(argv[1])) : 5;
  Scenario s = DefaultScenario();
  std::get<PlantParameters>(s.plant).coulomb_friction_n = 0.0;
  s.controller = ContinuousPdOptions{};
  s.reference = Reference::Step({0.0, 0.001, 0.1});
  s.duration_s = 31.0;
  const SignalLog log = Simulate(s).signals;
  IoRecord r;
  r.name = "closed_loop_step";
  const auto t = log.Column("t_s"), ref = log.Column("reference_m"), x = log.Column("position_m");
  r.t_s.assign(t.begin(), t.end());
  r.u.assign(ref.begin(), ref.end());
  r.y.assign(x.begin(), x.end());

  // Wall time, and the process's CPU time beside it: on a shared machine the second is what the
  // fit itself costs.
  std::vector<double> wall_s, cpu_s;
  IdentifyResult fit;
  for (int i = 0; i < repeats; ++i) {
    const auto start = std::chrono::steady_clock::now();
    const std::clock_t cpu_start = std::clock();
    fit = Identify({r}, IdentifyOptions{{3, 0, false}});
    cpu_s.push_back(static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC);
    wall_s.push_back(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  std::sort(wall_s.begin(), wall_s.end());
  std::sort(cpu_s.begin(), cpu_s.end());
  std::printf(
      "identify, %zu samples, 3 poles: median %.3f s wall (min %.3f), %.3f s CPU (min %.3f) "
      "over %d runs; fit %.2f %%, %s start\n",
      r.t_s.size(), wall_s[wall_s.size() / 2], wall_s.front(), cpu_s[cpu_s.size() / 2],
      cpu_s.front(), repeats, fit.mean_fit_percent(),
      fit.time_domain ? "time-domain" : "frequency");
  for (const Complex& p : fit.model.Poles())
    std::printf("  pole %.6g %+.6gj\n", p.real(), p.imag());
  return 0;
}
