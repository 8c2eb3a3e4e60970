// Speed and accuracy of hydroservo's simulator against the strongest plain baseline on the same
// model, in the same process, interleaved so that machine noise hits both alike.
//
// The baseline is what a competent user of Boost.Odeint writes for a sampled loop: one controlled
// runge_kutta_dopri5 (odeint's own step adjuster, the same per-state tolerances) kept for the whole
// run, its step size carried from one sample interval to the next (a step shortened to land on a
// sample does not shrink the next one), and its first-same-as-last derivative dropped only where
// the right-hand side changed (a new command, a clamp). The spool's stop as fairly as a plain
// solver can take it: the flow sees the spool clamped to +-x_v,max, and after every accepted step a
// spool beyond its stop is set onto it at rest.
//
// Accuracy is the largest position error on the 1 ms grid against an independent reference: the
// classical rk4 at a fixed h = 1e-6 s, which ends a step at every sample and locates the spool
// stop's events by root finding on its own substeps. Its own error is printed too, as its distance
// from rk4 at h = 2e-6 s (rk4's error scales with h^4: the h = 1e-6 s run is 16 times closer).
//
// Times are this thread's CPU time per run. Prints their medians and the median of the paired
// ratios (baseline / hydroservo).
//
//   hydroservo_bench_baseline [--repeat N] [--markdown]

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <random>
#include <string>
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

struct Trajectory {
  std::vector<double> positions_m;  // at every sample, and at the end
  long rhs_evaluations = 0;
  long steps = 0;
};

// The baseline: one controlled dopri5 across the run (see the file comment).
Trajectory RunOneStepper(const Scenario& s) {
  const auto& o = std::get<MicrocontrollerPdOptions>(s.controller);
  const PlantParameters& p = std::get<PlantParameters>(s.plant);
  const LoadPressurePlant plant(p);
  const Potentiometer sensor(s.sensor, p.half_stroke_m);
  std::mt19937_64 noise(s.sensor.seed);
  DiscreteStateLayout layout;
  const SampledLaw law(AsLaw(o), &p, p.supply_pressure_pa, layout);
  DiscreteState law_state = layout.initial();
  StateVector atol;
  atol.fill(1.0);
  for (std::size_t i = 0; i < plant.states().size(); ++i)
    atol[i] = plant.states()[i].default_absolute_tolerance;
  using Stepper =
      odeint::controlled_runge_kutta<odeint::runge_kutta_dopri5<StateVector>, PerStateErrorChecker>;
  Stepper stepper(PerStateErrorChecker(atol, s.solver.relative_tolerance, plant.states().size()));

  Trajectory run;
  const long samples = static_cast<long>(std::ceil(s.duration_s / o.sample_period_s - 1e-9));
  run.positions_m.reserve(static_cast<std::size_t>(samples) + 1);
  const double x_max = p.max_spool_position_m;
  double u = 0.0;
  const auto rhs = [&](const StateVector& xs, StateVector& d, double t) {
    ++run.rhs_evaluations;
    StateVector clamped = xs;
    clamped[kSpool] = std::clamp(xs[kSpool], -x_max, x_max);
    d.fill(0.0);
    plant.Derivatives(t, clamped, u, kSpoolFree, d);
  };
  StateVector x{};
  double dt = s.solver.initial_step_s;
  for (long k = 0; k < samples; ++k) {
    const double t_k = static_cast<double>(k) * o.sample_period_s;
    const double t_next = std::min(s.duration_s, t_k + o.sample_period_s);
    run.positions_m.push_back(x[kPosition]);
    const double u_new = law.Sample(
        law_state, {s.reference.Value(t_k), s.reference.Rate(t_k), s.reference.Acceleration(t_k)},
        sensor.Measure(x[kPosition], noise), x[kLoadPressure]);
    if (k == 0 || u_new != u) stepper.reset();  // the stored derivative belongs to the old command
    u = u_new;
    double t = t_k;
    while (t < t_next - 1e-12 * o.sample_period_s) {
      const double remaining = t_next - t;
      const bool clipped = dt >= remaining;
      const double carried = dt;
      double step = clipped ? remaining : dt;
      if (stepper.try_step(rhs, x, t, step) != odeint::success) {
        dt = step;
        continue;
      }
      ++run.steps;
      if (clipped) t = t_next;
      dt = clipped ? std::max(carried, step) : step;
      if (std::abs(x[kSpool]) > x_max) {
        x[kSpool] = std::copysign(x_max, x[kSpool]);
        x[kSpoolVelocity] = 0.0;
        stepper.reset();
      }
    }
  }
  run.positions_m.push_back(x[kPosition]);
  return run;
}

Trajectory RunHydroservo(const Scenario& s) {
  const SimulationResult r = Simulate(s);
  const auto p = r.signals.Column("position_m");
  return {{p.begin(), p.end()}, r.counters.rhs_evaluations, r.counters.steps};
}

Scenario FixedStepRk4(Scenario s, double h_s) {
  s.solver.method = SolverMethod::kRk4;
  s.solver.fixed_step_s = h_s;
  return s;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

double MaxError(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) {
    std::fprintf(stderr, "trajectories of %zu and %zu points cannot be compared\n", a.size(),
                 b.size());
    std::exit(1);
  }
  double worst = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) worst = std::max(worst, std::abs(a[i] - b[i]));
  return worst;
}

// This thread's CPU time (s): on a shared machine a run that is descheduled halfway would inflate
// its wall time, not this.
double ThreadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

template <class F>
double Seconds(F f) {
  const double t0 = ThreadCpuSeconds();
  f();
  return ThreadCpuSeconds() - t0;
}

std::string CpuName() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) return line.substr(line.find_first_not_of(" \t", colon + 1));
    }
  return "unknown CPU";
}

// 1234567 as "1,234,567": the README's style.
std::string Grouped(double v) {
  const std::string digits = std::to_string(static_cast<long long>(std::llround(v)));
  std::string out;
  for (std::size_t i = 0; i < digits.size(); ++i) {
    if (i > 0 && (digits.size() - i) % 3 == 0) out.push_back(',');
    out.push_back(digits[i]);
  }
  return out;
}

struct Row {
  std::string name;
  double median_s;
  long rhs_evaluations, steps;
  double max_error_m;
  double ratio;  // median of the paired ratios against hydroservo; 1 for hydroservo itself
};

}  // namespace

int main(int argc, char** argv) {
  int repeats = 51;
  bool markdown = false;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--markdown") == 0) {
      markdown = true;
    } else if (std::strcmp(argv[i], "--repeat") == 0 && i + 1 < argc) {
      repeats = std::atoi(argv[++i]);
    } else {
      std::fprintf(stderr, "usage: %s [--repeat N] [--markdown]\n", argv[0]);
      return 2;
    }
  }
  if (repeats < 1) {
    std::fprintf(stderr, "--repeat must be a whole number >= 1\n");
    return 2;
  }
  const Scenario s = DefaultScenario();

  const Trajectory reference = RunHydroservo(FixedStepRk4(s, 1e-6));
  const double reference_error_m =
      MaxError(reference.positions_m, RunHydroservo(FixedStepRk4(s, 2e-6)).positions_m) / 15.0;

  std::vector<double> ours_s, base_s, ratio;
  for (int i = 0; i < repeats; ++i) {
    const double ours = Seconds([&] { Simulate(s, {.record_signals = false}); });
    const double base = Seconds([&] { RunOneStepper(s); });
    ours_s.push_back(ours);
    base_s.push_back(base);
    ratio.push_back(base / ours);
  }
  const Trajectory ours = RunHydroservo(s);
  const Trajectory base = RunOneStepper(s);
  const Row rows[] = {
      {"hydroservo", Median(ours_s), ours.rhs_evaluations, ours.steps,
       MaxError(ours.positions_m, reference.positions_m), 1.0},
      {"odeint dopri5, one stepper", Median(base_s), base.rhs_evaluations, base.steps,
       MaxError(base.positions_m, reference.positions_m), Median(ratio)},
  };

  Scenario continuous = s;
  continuous.controller = ContinuousPdOptions{};
  std::vector<double> cont_s;
  for (int i = 0; i < repeats; ++i)
    cont_s.push_back(Seconds([&] { Simulate(continuous, {.record_signals = false}); }));
  const SolverCounters c = Simulate(continuous, {.record_signals = false}).counters;
  const std::string cpu = CpuName();

  if (markdown) {
    std::printf(
        "Default scenario (microcontroller PD at 1 kHz, 1 s simulated), `hydroservo_bench_baseline "
        "--repeat %d` on %s; the error is against rk4 at h = 1e-6 s (itself within %.1e m):\n\n",
        repeats, cpu.c_str(), reference_error_m);
    std::printf(
        "| default scenario, 1 s simulated | median CPU time | x real time | rhs evaluations | "
        "steps | "
        "max position error |\n|---|---|---|---|---|---|\n");
    for (const Row& r : rows) {
      char name[96];
      if (&r == &rows[0])
        std::snprintf(name, sizeof name, "%s", r.name.c_str());
      else
        std::snprintf(name, sizeof name, "%s (**%.2fx** slower)", r.name.c_str(), r.ratio);
      std::printf("| %s | %.3f ms | %s | %s | %s | %.1e m |\n", name, r.median_s * 1e3,
                  Grouped(s.duration_s / r.median_s).c_str(), Grouped(r.rhs_evaluations).c_str(),
                  Grouped(r.steps).c_str(), r.max_error_m);
    }
    std::printf(
        "\nThe continuous-PD loop (`examples/paper_continuous.toml`): %s times real time, %s "
        "right-hand-side evaluations and %s steps per simulated second.\n",
        Grouped(continuous.duration_s / Median(cont_s)).c_str(),
        Grouped(static_cast<double>(c.rhs_evaluations)).c_str(),
        Grouped(static_cast<double>(c.steps)).c_str());
    return 0;
  }
  std::printf("default scenario: microcontroller PD at 1 kHz, %g s simulated, %d repeats, on %s\n",
              s.duration_s, repeats, cpu.c_str());
  std::printf("reference: rk4 at h = 1e-6 s (its own error about %.2g m)\n", reference_error_m);
  std::printf("%-28s %13s %12s %10s %8s %20s %16s\n", "", "median CPU s", "x real time",
              "rhs evals", "steps", "max position error m", "time / hydroservo");
  for (const Row& r : rows)
    std::printf("%-28s %13.6f %12.0f %10ld %8ld %20.3g %16.2f\n", r.name.c_str(), r.median_s,
                s.duration_s / r.median_s, r.rhs_evaluations, r.steps, r.max_error_m, r.ratio);
  std::printf(
      "\ncontinuous PD (paper_continuous): %.0f x real time, %ld rhs evaluations and %ld "
      "steps per simulated second\n",
      continuous.duration_s / Median(cont_s), c.rhs_evaluations, c.steps);
  return 0;
}
