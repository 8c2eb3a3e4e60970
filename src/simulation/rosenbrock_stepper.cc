#include "simulation/rosenbrock_stepper.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "model/spool_valve.h"
#include "simulation/per_state_error_checker.h"
#include "simulation/pi_step_adjuster.h"
#include "simulation/rosenbrock4.h"
#include "simulation/state_count_dispatch.h"
#include "simulation/state_jacobian.h"

namespace hydroservo {
namespace {

// On the first N entries (the integrated states), its matrices N x N at compile time.
template <std::size_t N>
class RosenbrockStepper final : public Stepper {
  using Matrix = Eigen::Matrix<double, static_cast<int>(N), static_cast<int>(N)>;

 public:
  RosenbrockStepper(const SolverOptions& options, const StateVector& atol, double kink_step_s)
      : checker_(atol, options.relative_tolerance, N),
        atol_(atol),
        relative_tolerance_(options.relative_tolerance),
        min_step_s_(options.min_step_s),
        kink_step_s_(kink_step_s),
        suggested_step_s_(options.initial_step_s) {}

  // Its interpolant is good for locating a witness but not for a stiff state: it lands on the
  // outputs too.
  bool lands_on_outputs() const override { return true; }
  bool has_end_derivatives() const override { return true; }

  // One Jacobian, and one df/dt where the right-hand side moves with time, serve the trials.
  void TryStep(const PlantSystem& f, StepWindow& w, double t_limit, StepStart) override {
    const Plant& plant = *f.plant;
    const double t0 = w.t0;
    ++f.counters->jacobian_evaluations;
    StateJacobian(f, t0, w.x0, w.dxdt0, atol_, relative_tolerance_, evaluated_);
    jacobian_ = evaluated_;
    held_ = ModeHeldStates(f);
    dfdt_.fill(0.0);
    if (f.law->varies() || plant.time_varying()) {
      // A forward difference over sqrt(eps) of a second (or of t, later on): references, commands
      // and force tables vary over milliseconds at the fastest, so its truncation is about 1e-5
      // of df/dt and its rounding 1e-8 of f; it stays inside the interval, short of a jump.
      const double delta_s =
          std::min(std::sqrt(std::numeric_limits<double>::epsilon()) * std::max(1.0, std::abs(t0)),
                   0.5 * (t_limit - t0));
      StateVector f_later;
      f(t0 + delta_s, w.x0, f_later);
      for (std::size_t i = 0; i < N; ++i)
        dfdt_[i] = (f_later[i] - w.dxdt0[i]) / ((t0 + delta_s) - t0);
    }
    StateVector error;
    for (;;) {
      const double remaining_s = t_limit - t0;
      const bool last = suggested_step_s_ >= remaining_s * (1.0 - 1e-12);
      const double dt = last ? remaining_s : suggested_step_s_;
      Rosenbrock4Step(f, N, t0, w.x0, w.dxdt0, dfdt_, jacobian_, held_, dt, w.x1, error);
      const double norm = checker_.template NormOver<N>(w.x0, error);
      // The Jacobian at x0 holds on x0's side of a kink (a contact starting or ending): a step
      // across one is shortened to a sliver, where its error is negligible. The error estimate
      // shares the Jacobian and misses it (a piston leaving its end stop read its velocity 90 %
      // off on the next output).
      if (norm <= 1.0 && dt > kink_step_s_ && CrossesKink(plant, w)) {
        Reject(std::max(0.25 * dt, kink_step_s_), f, w);
        continue;
      }
      if (norm <= 1.0) {
        ++f.counters->steps;
        w.t1 = last ? t_limit : t0 + dt;
        f(w.t1, w.x1, w.dxdt1);
        // A step cut short to land on t_limit says nothing of the step its error allows, and
        // its small error, in the PI controller's memory, shrank the next step: the press fed by
        // a pump took 2 steps per sample (7290 over 4000 samples) where it takes 6627 so.
        if (!last) suggested_step_s_ = adjuster_.increase_step(dt, norm, 0);
        return;
      }
      Reject(adjuster_.decrease_step(dt, norm, 0), f, w);
    }
  }

  // A step of its own from (t0, x0). The Hermite interpolant's end derivatives carry a stiff
  // mode's residual times its eigenvalue (a light mass's velocity read 0.0078 m/s off between
  // samples), fine for finding where a witness crosses but not for the state there.
  StateVector StateAt(const PlantSystem& f, const StepWindow& w, double s) override {
    if (s <= w.t0) return w.x0;  // a step of 0 divides by it
    StateVector xs, error;
    Rosenbrock4Step(f, N, w.t0, w.x0, w.dxdt0, dfdt_, jacobian_, held_, s - w.t0, xs, error);
    return xs;
  }

  // The cubic Hermite interpolant on both ends' states and derivatives, 3rd order as the step's
  // error estimate; written from x0 so that a state that does not move (a held spool) is not
  // blurred by rounding.
  StateVector TrajectoryAt(const PlantSystem&, const StepWindow& w, double s) override {
    StateVector xs = w.x0;
    const double h = w.t1 - w.t0, th = (s - w.t0) / h, rest = 1.0 - th;
    const double w_x1 = th * th * (3.0 - 2.0 * th), w_f0 = th * rest * rest * h,
                 w_f1 = -th * th * rest * h;
    for (std::size_t i = 0; i < N; ++i)
      xs[i] = w.x0[i] + w_x1 * (w.x1[i] - w.x0[i]) + w_f0 * w.dxdt0[i] + w_f1 * w.dxdt1[i];
    return xs;
  }

  FailureHints hints() const override {
    return {
        "a parameter or command that is NaN or infinite, or a solver that diverged (tighten "
        "the tolerances)",
        "; or rosenbrock diverging: tighten the tolerances",
        "too much work: a long run (raise [solver] max_steps), or an end-stop contact that is "
        "too stiff"};
  }

 private:
  void Reject(double dt, const PlantSystem& f, const StepWindow& w) {
    ++f.counters->rejected_steps;
    suggested_step_s_ = dt;
    CheckStepSize(dt, min_step_s_, f, w);
  }

  // Whether the trial step's ends lie on either side of one of the plant's kinks.
  static bool CrossesKink(const Plant& plant, const StepWindow& w) {
    for (int k = 0; k < plant.kink_count(); ++k)
      if ((plant.KinkValue(k, w.x0) > 0.0) != (plant.KinkValue(k, w.x1) > 0.0)) return true;
    return false;
  }

  // The states the mode holds still: a spool on its stop (Plant::spool: free is mode 0).
  static HeldStates ModeHeldStates(const PlantSystem& f) {
    HeldStates held{};
    if (f.mode != kSpoolFree && f.plant->spool()) {
      const auto i = static_cast<std::size_t>(f.plant->spool()->position_index());
      held[i] = held[i + 1] = true;
    }
    return held;
  }

  PerStateErrorChecker checker_;
  StateVector atol_;
  double relative_tolerance_;
  double min_step_s_;
  double kink_step_s_;
  double suggested_step_s_;
  PiStepAdjuster adjuster_{1.0 / rosenbrock4::kErrorOrder};
  // Of the current step, at (t0, x0): d(dx/dt)/dx (as StateJacobian gives it, and sized), and
  // d(dx/dt)/dt (0 under a held command).
  SmallMatrix evaluated_;
  Matrix jacobian_;
  StateVector dfdt_{};
  HeldStates held_{};
};

}  // namespace

std::unique_ptr<Stepper> MakeRosenbrockStepper(const SolverOptions& options,
                                               const StateVector& atol, std::size_t state_count,
                                               double kink_step_s) {
  return MakeForStateCount<RosenbrockStepper>(state_count, options, atol, kink_step_s);
}

}  // namespace hydroservo
