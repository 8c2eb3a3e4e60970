// Speed and accuracy of hydroservo's simulator against plain baselines on the same model, in the
// same process, interleaved so that machine noise hits both alike. A baseline is Boost.Odeint's
// controlled runge_kutta_dopri5 restarted at every controller sample: integrate_adaptive from t_k
// to t_k+1 with the same per-state tolerances, the spool stop applied as a clamp after each sample
// interval (the usual shortcut). Two first-step guesses:
//   restart     the scenario's initial_step_s, as a solver restarted from scratch begins;
//   restart-T   the sample period itself, a guess that a 1 ms step will do (the strongest plain
//               baseline here: most samples take one step).
// Accuracy: the largest position error on the 1 ms grid against the same scenario at tolerances
// 1e4 times tighter. Prints medians and the medians of the paired ratios.
//
//   hydroservo_bench_baseline [repeats]

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

#include <boost/numeric/odeint.hpp>

#include "control/sampled_law.h"
#include "model/load_pressure_plant.h"
#include "sensors/potentiometer.h"
#include "simulation/per_state_error_checker.h"
#include "simulation/simulator.h"

namespace {

using namespace hydroservo;
namespace odeint = boost::numeric::odeint;

struct BaselineRun {
  std::vector<double> positions_m;  // at every sample
  long rhs_evaluations = 0;
};

BaselineRun RunBaseline(const Scenario& s, double first_step_s) {
  const auto& o = std::get<MicrocontrollerPdOptions>(s.controller);
  const LoadPressurePlant plant(std::get<PlantParameters>(s.plant));
  const Potentiometer sensor(s.sensor, std::get<PlantParameters>(s.plant).half_stroke_m);
  std::mt19937_64 noise(s.sensor.seed);
  SampledLaw law(AsLaw(o), &std::get<PlantParameters>(s.plant),
                 std::get<PlantParameters>(s.plant).supply_pressure_pa);
  using Stepper =
      odeint::controlled_runge_kutta<odeint::runge_kutta_dopri5<StateVector>, PerStateErrorChecker>;
  BaselineRun run;
  StateVector x{};
  StateVector atol;
  atol.fill(1.0);
  for (std::size_t i = 0; i < plant.states().size(); ++i)
    atol[i] = plant.states()[i].default_absolute_tolerance;
  const long samples = static_cast<long>(std::ceil(s.duration_s / o.sample_period_s - 1e-9));
  run.positions_m.reserve(static_cast<std::size_t>(samples) + 1);
  const double x_max = std::get<PlantParameters>(s.plant).max_spool_position_m;
  for (long k = 0; k < samples; ++k) {
    const double t_k = static_cast<double>(k) * o.sample_period_s;
    run.positions_m.push_back(x[kPosition]);
    const double u =
        law.Sample({s.reference.Value(t_k), s.reference.Rate(t_k), s.reference.Acceleration(t_k)},
                   sensor.Measure(x[kPosition], noise), x[kLoadPressure]);
    auto rhs = [&](const StateVector& xs, StateVector& d, double t) {
      ++run.rhs_evaluations;
      d.fill(0.0);
      plant.Derivatives(t, xs, u, kSpoolFree, d);
    };
    Stepper stepper(PerStateErrorChecker(atol, s.solver.relative_tolerance));
    odeint::integrate_adaptive(stepper, rhs, x, t_k, t_k + o.sample_period_s, first_step_s);
    if (std::abs(x[kSpool]) > x_max) {
      x[kSpool] = std::copysign(x_max, x[kSpool]);
      x[kSpoolVelocity] = 0.0;
    }
  }
  run.positions_m.push_back(x[kPosition]);
  return run;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

double MaxError(const std::vector<double>& a, const std::vector<double>& b) {
  double worst = 0.0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i)
    worst = std::max(worst, std::abs(a[i] - b[i]));
  return worst;
}

std::vector<double> Positions(const SimulationResult& r) {
  const auto p = r.signals.Column("position_m");
  return {p.begin(), p.end()};
}

template <class F>
double Seconds(F f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::max(1, std::atoi(argv[1])) : 51;
  const Scenario s = DefaultScenario();
  const double period_s = std::get<MicrocontrollerPdOptions>(s.controller).sample_period_s;
  Scenario tight = s;
  tight.solver.relative_tolerance *= 1e-4;
  for (const StateInfo& state : LoadPressurePlant(std::get<PlantParameters>(s.plant)).states())
    tight.solver.absolute_tolerance.Set(state.name, 1e-4 * state.default_absolute_tolerance);
  const std::vector<double> truth = Positions(Simulate(tight));

  const double first_steps[] = {s.solver.initial_step_s, period_s};
  const char* names[] = {"restart", "restart-T"};
  std::vector<double> ours_s;
  std::vector<double> base_s[2], ratio[2];
  for (int i = 0; i < repeats; ++i) {
    const double ours = Seconds([&] { Simulate(s, false); });
    ours_s.push_back(ours);
    for (int b = 0; b < 2; ++b) {
      const double t = Seconds([&] { RunBaseline(s, first_steps[b]); });
      base_s[b].push_back(t);
      ratio[b].push_back(t / ours);
    }
  }

  const SimulationResult ours = Simulate(s);
  std::printf("default scenario: microcontroller PD at 1 kHz, %g s simulated, %d repeats\n",
              s.duration_s, repeats);
  std::printf("%-11s %13s %12s %10s %8s %20s %14s\n", "", "median wall s", "x real time",
              "rhs evals", "steps", "max position error m", "time / ours");
  std::printf("%-11s %13.6f %12.0f %10ld %8ld %20.3g %14s\n", "hydroservo", Median(ours_s),
              s.duration_s / Median(ours_s), ours.counters.rhs_evaluations, ours.counters.steps,
              MaxError(Positions(ours), truth), "1");
  for (int b = 0; b < 2; ++b) {
    const BaselineRun run = RunBaseline(s, first_steps[b]);
    std::printf("%-11s %13.6f %12.0f %10ld %8s %20.3g %14.2f\n", names[b], Median(base_s[b]),
                s.duration_s / Median(base_s[b]), run.rhs_evaluations, "-",
                MaxError(run.positions_m, truth), Median(ratio[b]));
  }

  Scenario continuous = s;
  continuous.controller = ContinuousPdOptions{};
  std::vector<double> cont_s;
  for (int i = 0; i < repeats; ++i) cont_s.push_back(Seconds([&] { Simulate(continuous, false); }));
  const SolverCounters c = Simulate(continuous, false).counters;
  std::printf(
      "\ncontinuous PD (paper_continuous): %.0f x real time, %ld rhs evaluations and %ld "
      "steps per simulated second\n",
      continuous.duration_s / Median(cont_s), c.rhs_evaluations, c.steps);
  return 0;
}
