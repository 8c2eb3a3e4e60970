// Identification speed on long records (issues 15 and 14.3), the time-domain path a user takes
// for records whose input is not periodic:
// - step: a 31 s closed-loop step of the paper's loop at 1 kHz (31,001 samples; continuous PD,
//   no Coulomb friction, 1 mm), three poles from reference to position, `identify --order 3`;
// - chirp: `experiment --signal chirp --duration-s 200` on the default plant (1 to 6 Hz, 1 V,
//   open loop; 200,001 samples), command to position, `identify --order 3 --integrator`.
// Prints per case the median wall and CPU time of the repeats, the fit and the fitted poles (the
// same every repeat: the fit is deterministic).
//
//   hydroservo_bench_identify [repeats] [step|chirp|all]

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>
#include <vector>

#include "identification/identify.h"
#include "io/record_from_signals.h"
#include "simulation/experiment.h"
#include "simulation/simulator.h"

namespace {

using namespace hydroservo;

IoRecord ClosedLoopStep() {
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
  return r;
}

IoRecord Chirp() {
  ExperimentOptions o;
  o.kind = ExcitationKind::kChirp;
  o.frequencies_hz = {1.0, 6.0};
  o.chirp_duration_s = 200.0;
  const std::vector<ExperimentRun> runs = PlanExperiment(DefaultScenario(), o);
  return RecordFromSignals("chirp", Simulate(runs.front().scenario).signals);
}

void Run(const char* label, const IoRecord& r, const ModelStructure& m, int repeats) {
  // Wall time, and the process's CPU time beside it: on a shared machine the second is what the
  // fit itself costs.
  std::vector<double> wall_s, cpu_s;
  IdentifyResult fit;
  for (int i = 0; i < repeats; ++i) {
    const auto start = std::chrono::steady_clock::now();
    const std::clock_t cpu_start = std::clock();
    fit = Identify({r}, IdentifyOptions{m});
    cpu_s.push_back(static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC);
    wall_s.push_back(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  std::sort(wall_s.begin(), wall_s.end());
  std::sort(cpu_s.begin(), cpu_s.end());
  std::printf(
      "identify %s, %zu samples, %d poles%s: median %.3f s wall (min %.3f), %.3f s CPU (min "
      "%.3f) over %d runs; fit %.6f %%, %s start, %d output-error iterations\n",
      label, r.t_s.size(), m.den_order, m.integrator ? " (integrator)" : "",
      wall_s[wall_s.size() / 2], wall_s.front(), cpu_s[cpu_s.size() / 2], cpu_s.front(), repeats,
      fit.mean_fit_percent(), fit.time_domain ? "time-domain" : "frequency",
      fit.output_error_iterations);
  for (const Complex& p : fit.model.Poles())
    std::printf("  pole %.10g %+.10gj\n", p.real(), p.imag());
  const TransferFunction g = fit.model.Normalized();
  std::printf("  numerator");
  for (double c : g.num().coefficients()) std::printf(" %.10g", c);
  std::printf("\n  denominator");
  for (double c : g.den().coefficients()) std::printf(" %.10g", c);
  std::printf("\n");
}

}  // namespace

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::max(1, std::atoi(argv[1])) : 3;
  const std::string which = argc > 2 ? argv[2] : "all";
  if (which == "step" || which == "all") Run("step", ClosedLoopStep(), {3, 0, false}, repeats);
  if (which == "chirp" || which == "all") Run("chirp", Chirp(), {3, 0, true}, repeats);
  return 0;
}
