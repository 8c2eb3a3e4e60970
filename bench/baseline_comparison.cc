// Speed and accuracy of hydroservo's simulator against a plain baseline on the same model, in the
// same process: Boost.Odeint's controlled runge_kutta_dopri5 restarted at every controller sample
// (integrate_adaptive from t_k to t_k+1 with the same per-state tolerances), the spool stop applied
// as a clamp after each sample interval. Prints medians and their ratio.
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

#include "control/microcontroller_pd.h"
#include "model/servo_plant.h"
#include "sensors/potentiometer.h"
#include "simulation/simulator.h"

namespace {

using namespace hydroservo;
namespace odeint = boost::numeric::odeint;

class PerStateChecker {
 public:
  PerStateChecker(const PlantState& atol, double rtol) : atol_(atol), rtol_(rtol) {}
  template <class Algebra>
  double error(Algebra&, const PlantState& x_old, const PlantState&, PlantState& err,
               double) const {
    double worst = 0.0;
    for (std::size_t i = 0; i < err.size(); ++i)
      worst = std::max(worst, std::abs(err[i]) / (atol_[i] + rtol_ * std::abs(x_old[i])));
    return worst;
  }

 private:
  PlantState atol_;
  double rtol_;
};

// The baseline: one integrate_adaptive per sample; returns the position at every sample.
std::vector<double> RunBaseline(const Scenario& s, long* rhs_evaluations) {
  const auto& o = std::get<MicrocontrollerPdOptions>(s.controller);
  const ServoPlant plant(s.plant);
  const Potentiometer sensor(s.sensor, s.plant.half_stroke_m);
  std::mt19937_64 noise(s.sensor.seed);
  MicrocontrollerPdState state = MakeMicrocontrollerPdState(o);
  using Stepper =
      odeint::controlled_runge_kutta<odeint::runge_kutta_dopri5<PlantState>, PerStateChecker>;
  PlantState x = s.initial_state;
  const long samples = static_cast<long>(std::ceil(s.duration_s / o.sample_period_s - 1e-9));
  std::vector<double> positions;
  positions.reserve(static_cast<std::size_t>(samples) + 1);
  const double x_max = s.plant.max_spool_position_m;
  for (long k = 0; k < samples; ++k) {
    const double t_k = static_cast<double>(k) * o.sample_period_s;
    positions.push_back(x[kPosition]);
    const double u = MicrocontrollerPdSample(o, state, s.reference.Value(t_k),
                                             sensor.Measure(x[kPosition], noise));
    auto rhs = [&](const PlantState& xs, PlantState& d, double) {
      ++*rhs_evaluations;
      plant.Derivatives(xs, u, SpoolMode::kFree, d);
    };
    Stepper stepper(PerStateChecker(s.solver.absolute_tolerance, s.solver.relative_tolerance));
    odeint::integrate_adaptive(stepper, rhs, x, t_k, t_k + o.sample_period_s, o.sample_period_s);
    if (std::abs(x[kSpool]) > x_max) {  // the stop as a clamp after the step that overshot
      x[kSpool] = std::copysign(x_max, x[kSpool]);
      x[kSpoolVelocity] = 0.0;
    }
  }
  positions.push_back(x[kPosition]);
  return positions;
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
  std::vector<double> p;
  for (const auto& row : r.signals) p.push_back(row.position_m);
  return p;
}

template <class F>
double Seconds(F f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::max(1, std::atoi(argv[1])) : 21;
  Scenario s = DefaultScenario();
  // The reference: the same run at tolerances 1e4 times tighter.
  Scenario tight = s;
  tight.solver.relative_tolerance *= 1e-4;
  for (double& a : tight.solver.absolute_tolerance) a *= 1e-4;
  const std::vector<double> truth = Positions(Simulate(tight));

  long baseline_rhs = 0;
  const double ours_error = MaxError(Positions(Simulate(s)), truth);
  const double baseline_error = MaxError(RunBaseline(s, &baseline_rhs), truth);
  const long ours_rhs = Simulate(s, false).counters.rhs_evaluations;

  std::vector<double> ours_s, baseline_s, ratio;
  for (int i = 0; i < repeats; ++i) {
    long rhs = 0;
    const double a = Seconds([&] { Simulate(s, false); });
    const double b = Seconds([&] { RunBaseline(s, &rhs); });
    ours_s.push_back(a);
    baseline_s.push_back(b);
    ratio.push_back(b / a);
  }
  std::printf("default scenario (microcontroller PD at 1 kHz, %g s simulated), %d repeats\n",
              s.duration_s, repeats);
  std::printf("%-10s %14s %14s %16s %22s\n", "", "median wall s", "x real time", "rhs evaluations",
              "max position error m");
  std::printf("%-10s %14.6g %14.0f %16ld %22.3g\n", "hydroservo", Median(ours_s),
              s.duration_s / Median(ours_s), ours_rhs, ours_error);
  std::printf("%-10s %14.6g %14.0f %16ld %22.3g\n", "baseline", Median(baseline_s),
              s.duration_s / Median(baseline_s), baseline_rhs / (repeats + 1), baseline_error);
  std::printf("median speed ratio baseline / hydroservo: %.2f\n", Median(ratio));
  return 0;
}
