#include "simulation/dopri5_stepper.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

#include <boost/numeric/odeint/stepper/controlled_runge_kutta.hpp>
#include <boost/numeric/odeint/stepper/runge_kutta_dopri5.hpp>

#include "model/spool_valve.h"
#include "simulation/per_state_error_checker.h"
#include "simulation/pi_step_adjuster.h"
#include "simulation/prefix_algebra.h"
#include "simulation/state_count_dispatch.h"

namespace hydroservo {
namespace {

namespace odeint = boost::numeric::odeint;

constexpr double kDopri5ErrorExponent = 0.2;  // 1/5 for the 4th-order error estimate

// The error norm over the N integrated states: odeint's error buffer is not written past them.
template <std::size_t N>
struct PrefixErrorChecker {
  PerStateErrorChecker all;
  template <class Algebra>
  double error(Algebra&, const StateVector& x_old, const StateVector& /*dxdt_old*/,
               StateVector& x_err, double /*dt*/) const {
    return all.NormOver<N>(x_old, x_err);
  }
};

// Dormand-Prince on the first N entries (the integrated states): the entries past them cost no
// stage arithmetic, error norm or interpolation, and keep their step-start values.
template <std::size_t N>
class Dopri5Stepper final : public Stepper {
  using ControlledDopri5 = odeint::controlled_runge_kutta<
      odeint::runge_kutta_dopri5<ZeroedStageState, double, ZeroedStageState, double,
                                 PrefixAlgebra<N>>,
      PrefixErrorChecker<N>, PiStepAdjuster>;

 public:
  Dopri5Stepper(const SolverOptions& options, const StateVector& atol)
      : controlled_(
            PrefixErrorChecker<N>{PerStateErrorChecker(atol, options.relative_tolerance, N)},
            PiStepAdjuster(kDopri5ErrorExponent)),
        atol_(atol),
        min_step_s_(options.min_step_s),
        suggested_step_s_(options.initial_step_s) {}

  bool spans_samples() const override { return true; }
  bool lands_on_outputs() const override { return false; }
  bool has_end_derivatives() const override { return true; }

  void TryStep(const PlantSystem& f, StepWindow& w, double t_limit, StepStart start) override {
    if (f.SpoolClosed()) LimitStepForSpool(f, w, start.command_jumped);
    const auto system = [&f](const StateVector& s, StateVector& d, double ts) { f(ts, s, d); };
    std::copy(w.x0.begin() + N, w.x0.end(), w.x1.begin() + N);
    for (;;) {
      const double remaining_s = t_limit - w.t0;
      // Land exactly on t_limit; keep the controller's suggestion for the next interval.
      const bool last = suggested_step_s_ >= remaining_s * (1.0 - 1e-12);
      double dt = last ? remaining_s : suggested_step_s_;
      double t_try = w.t0;
      if (controlled_.try_step(system, w.x0, w.dxdt0, t_try, w.x1, w.dxdt1, dt) ==
          odeint::success) {
        ++f.counters->steps;
        w.t1 = last ? t_limit : t_try;
        if (f.SpoolClosed()) f.AdvanceSpool(w.x1, w.t1);
        if (!last || dt > suggested_step_s_) suggested_step_s_ = dt;
        return;
      }
      ++f.counters->rejected_steps;
      suggested_step_s_ = dt;
      CheckStepSize(dt, min_step_s_, f, w);
    }
  }

  StateVector StateAt(const PlantSystem& f, const StepWindow& w, double s) override {
    StateVector xs = w.x0;
    controlled_.stepper().calc_state(s, xs, w.x0, w.dxdt0, w.t0, w.x1, w.dxdt1, w.t1);
    if (f.SpoolClosed()) {
      for (std::size_t j : f.spool_states) xs[j] = w.x0[j];
      f.AdvanceSpool(xs, s);
    }
    return xs;
  }

  FailureHints hints() const override {
    return {
        "a parameter or command that is NaN or infinite, or a solver that diverged (tighten "
        "the tolerances, or use method = \"rosenbrock\" for a stiff parameter set)",
        "; or dopri5 diverging: tighten the tolerances, or use method = \"rosenbrock\" for a "
        "stiff parameter set",
        "too much work: a long run (raise [solver] max_steps), a stiff parameter set that "
        "holds dopri5 to its stability limit (method = \"rosenbrock\" takes far fewer steps "
        "there), or an end-stop contact that is too stiff"};
  }

 private:
  // The closed-form spool's bounds on the next step: its response time after a command change,
  // and, while an underdamped spool rings above its tolerance, half its damped period, so that
  // the stages follow the oscillation in the flow rather than alias it (a spool at zeta = 0.01
  // was 135 nm off rk4 without it).
  void LimitStepForSpool(const PlantSystem& f, const StepWindow& w, bool command_jumped) {
    const SpoolValve& spool = *f.closed_spool;
    if (command_jumped) suggested_step_s_ = std::min(suggested_step_s_, spool.response_time_s());
    if (f.mode == kSpoolFree && std::isfinite(spool.half_damped_period_s()) &&
        spool.RingingAmplitude_m(w.x0, f.law->held_v) > atol_[f.spool_states[0]])
      suggested_step_s_ = std::min(suggested_step_s_, spool.half_damped_period_s());
  }

  ControlledDopri5 controlled_;
  StateVector atol_;
  double min_step_s_;
  double suggested_step_s_;
};

}  // namespace

std::unique_ptr<Stepper> MakeDopri5Stepper(const SolverOptions& options, const StateVector& atol,
                                           std::size_t state_count) {
  return MakeForStateCount<Dopri5Stepper>(state_count, options, atol);
}

}  // namespace hydroservo
