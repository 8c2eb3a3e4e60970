#include "simulation/plant_integrator.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <fmt/format.h>
#include <boost/numeric/odeint/stepper/controlled_runge_kutta.hpp>
#include <boost/numeric/odeint/stepper/runge_kutta4.hpp>
#include <boost/numeric/odeint/stepper/runge_kutta_dopri5.hpp>

#include "model/spool_valve.h"
#include "simulation/locate_root.h"
#include "simulation/per_state_error_checker.h"
#include "simulation/pi_step_adjuster.h"
#include "simulation/rosenbrock4.h"
#include "simulation/simulation_error.h"
#include "simulation/state_jacobian.h"

namespace hydroservo {
namespace {

namespace odeint = boost::numeric::odeint;

constexpr double kDopri5ErrorExponent = 0.2;  // 1/5 for the 4th-order error estimate

using Dopri5 = odeint::runge_kutta_dopri5<StateVector>;
using ControlledDopri5 =
    odeint::controlled_runge_kutta<Dopri5, PerStateErrorChecker, PiStepAdjuster>;
using Rk4 = odeint::runge_kutta4<StateVector>;

}  // namespace

struct PlantIntegrator::Impl {
  Impl(const Plant& plant_in, const SolverOptions& options_in, const StateVector& atol_in,
       const StateVector& x0, std::size_t state_count, double output_step_in, OutputSink sink_in)
      : plant(plant_in),
        options(options_in),
        plant_states(plant_in.states().size()),
        integrated_states(state_count),
        atol(atol_in),
        controlled(PerStateErrorChecker(atol_in, options_in.relative_tolerance),
                   PiStepAdjuster(kDopri5ErrorExponent)),
        rosenbrock_checker(atol_in, options_in.relative_tolerance),
        x(x0),
        output_step_s(output_step_in),
        time_epsilon_s(1e-9 * output_step_in),
        kink_step_s(std::max(1e-4 * output_step_in, options_in.min_step_s)),
        suggested_step_s(options_in.initial_step_s),
        sink(std::move(sink_in)),
        closed_spool(options_in.spool_in_closed_form && options_in.method == SolverMethod::kDopri5
                         ? plant_in.spool()
                         : nullptr) {
    // FindCrossing takes the free mode's witness 0 for the spool's stop (Plant::spool): a plant
    // that breaks that contract has its spool stepped, which is always right.
    if (closed_spool &&
        plant_in.witnesses(kSpoolFree).data() != closed_spool->witnesses(kSpoolFree).data())
      closed_spool = nullptr;
    if (closed_spool) {
      const auto i = static_cast<std::size_t>(closed_spool->position_index());
      spool_states = {i, i + 1};
      spool_tolerance_m = atol[i];
    }
  }

  const Plant& plant;
  const SolverOptions options;
  std::size_t plant_states;
  std::size_t integrated_states;  // the plant's and the controller's continuous states
  StateVector atol;
  ControlledDopri5 controlled;
  // rosenbrock's error norm and step control (odeint's controller drives dopri5 alone).
  PerStateErrorChecker rosenbrock_checker;
  // Of the current step, at (t0, x0): d(dx/dt)/dx, and d(dx/dt)/dt (0 under a held command).
  SmallMatrix rosenbrock_jacobian;
  StateVector rosenbrock_dfdt{};
  HeldStates rosenbrock_held{};
  PiStepAdjuster rosenbrock_adjuster{1.0 / rosenbrock4::kErrorOrder};
  Rk4 rk4;
  double t = 0.0;
  StateVector x;
  StateVector dxdt{};
  bool dxdt_valid = false;
  PlantMode mode = 0;
  double output_step_s;
  double time_epsilon_s;
  // The longest rosenbrock step across a kink: a ten-thousandth of the output step (min_step_s
  // if longer).
  double kink_step_s;
  long next_output = 0;
  double suggested_step_s;
  SolverCounters counters;
  OutputSink sink;
  // The spool in closed form (SolverOptions::spool_in_closed_form), else nullptr. Its states then
  // have derivative 0 in the steps (so no error either) and are set from Advance instead.
  const SpoolValve* closed_spool;
  std::array<std::size_t, 2> spool_states{};
  double spool_tolerance_m = 0.0;  // the spool position's absolute tolerance
  // The held command jumped or the spool left its stop: the next step starts no longer than the
  // spool's response time (SpoolValve::response_time_s), its growth from there the controller's.
  bool spool_transient = true;

  // The last accepted trial step, from (t0, x0) to (t1, x1), valid for interpolation.
  double t0 = 0.0, t1 = 0.0;
  StateVector x0{}, dxdt0{}, x1{}, dxdt1{};

  double NextOutputTime() const { return static_cast<double>(next_output) * output_step_s; }

  // Under a held command with the spool in closed form: the spool of `state`, which is the
  // step's start spool (its derivative is 0 in the steps), carried to time_s.
  bool SpoolClosed(const CommandLaw& law) const { return closed_spool && !law.varies(); }
  void AdvanceSpool(const CommandLaw& law, StateVector& state, double time_s) const {
    closed_spool->Advance(state, law.held_v, mode, time_s - t0);
  }

  void Rhs(const CommandLaw& law, const StateVector& state, StateVector& deriv, double time_s) {
    ++counters.rhs_evaluations;
    if (SpoolClosed(law)) {
      counters.spool_in_closed_form = true;
      StateVector q = state;
      AdvanceSpool(law, q, time_s);
      plant.Derivatives(time_s, q, law.held_v, mode, deriv);
      for (std::size_t j : spool_states) deriv[j] = 0.0;
    } else {
      plant.Derivatives(time_s, state, law.Command(time_s, state, mode), mode, deriv);
    }
    // Every entry past the plant's: odeint's stage buffers are not zeroed.
    std::fill(deriv.begin() + static_cast<std::ptrdiff_t>(plant_states), deriv.end(), 0.0);
    law.ControllerDerivatives(time_s, state, mode, deriv);
  }

  // Whether the trial step's ends lie on either side of one of the plant's kinks.
  bool CrossesKink() const {
    for (int k = 0; k < plant.kink_count(); ++k)
      if ((plant.KinkValue(k, x0) > 0.0) != (plant.KinkValue(k, x1) > 0.0)) return true;
    return false;
  }

  // The states the mode holds still: a spool on its stop (Plant::spool: free is mode 0).
  HeldStates ModeHeldStates() const {
    HeldStates held{};
    if (mode != kSpoolFree && plant.spool()) {
      const auto i = static_cast<std::size_t>(plant.spool()->position_index());
      held[i] = held[i + 1] = true;
    }
    return held;
  }

  // The state at s inside the accepted rosenbrock step: a step of its own from (t0, x0). The
  // Hermite interpolant's end derivatives carry a stiff mode's residual times its eigenvalue
  // (a light mass's velocity read 0.0078 m/s off between samples), fine for finding where a
  // witness crosses but not for the state there.
  StateVector RosenbrockStateAt(const CommandLaw& law, double s) {
    if (s >= t1) return x1;
    if (s <= t0) return x0;  // a step of 0 divides by it
    StateVector xs, error;
    Rosenbrock4Step([&](double ts, const StateVector& q, StateVector& d) { Rhs(law, q, d, ts); },
                    integrated_states, t0, x0, dxdt0, rosenbrock_dfdt, rosenbrock_jacobian,
                    rosenbrock_held, s - t0, xs, error);
    return xs;
  }

  // The state the run takes at s in [t0, t1]: the interpolant, or rosenbrock's own step to s.
  StateVector StateAlongStep(const CommandLaw& law, double s) {
    return options.method == SolverMethod::kRosenbrock ? RosenbrockStateAt(law, s)
                                                       : Interpolate(law, s);
  }

  // The trial step's trajectory at s in [t0, t1]: dopri5's dense output, an rk4 step to s, or
  // rosenbrock's cubic Hermite interpolant (for locating witnesses only: RosenbrockStateAt).
  StateVector Interpolate(const CommandLaw& law, double s) {
    if (s >= t1) return x1;
    StateVector xs;
    if (options.method == SolverMethod::kRosenbrock) {
      // The cubic Hermite interpolant on both ends' states and derivatives, 3rd order as the
      // step's error estimate; written from x0 so that a state that does not move (a held
      // spool) is not blurred by rounding.
      const double h = t1 - t0, th = (s - t0) / h, rest = 1.0 - th;
      const double w_x1 = th * th * (3.0 - 2.0 * th), w_f0 = th * rest * rest * h,
                   w_f1 = -th * th * rest * h;
      for (std::size_t i = 0; i < xs.size(); ++i)
        xs[i] = x0[i] + w_x1 * (x1[i] - x0[i]) + w_f0 * dxdt0[i] + w_f1 * dxdt1[i];
    } else if (options.method == SolverMethod::kDopri5) {
      controlled.stepper().calc_state(s, xs, x0, dxdt0, t0, x1, dxdt1, t1);
      if (SpoolClosed(law)) {
        for (std::size_t j : spool_states) xs[j] = x0[j];
        AdvanceSpool(law, xs, s);
      }
    } else {
      auto system = [&](const StateVector& q, StateVector& d, double ts) { Rhs(law, q, d, ts); };
      rk4.do_step(system, x0, t0, xs, s - t0);
    }
    return xs;
  }

  // Emits the grid outputs before `to` (not within rounding of it) along the trial step.
  void EmitUpTo(double to, const CommandLaw& law) { EmitBelow(to - time_epsilon_s, law, true); }
  // Emits the outputs at the current time (within rounding) and before it.
  void EmitNow(const CommandLaw& law) { EmitBelow(t + time_epsilon_s, law, false); }
  void EmitBelow(double limit, const CommandLaw& law, bool along_step) {
    if (!sink) return;
    while (NextOutputTime() < limit) {
      const double t_out = NextOutputTime();
      sink(t_out, along_step ? StateAlongStep(law, t_out) : x, mode, law);
      ++next_output;
    }
  }

  void CheckHealthy(const StateVector& s, double time_s) const {
    for (double v : s)
      if (!std::isfinite(v))
        throw SimulationError(
            TerminationStatus::kNonFiniteState, "the state is not finite", time_s, plant, s,
            options.method == SolverMethod::kRk4
                ? "a parameter or command that is NaN or infinite, or a fixed step too long "
                  "for the dynamics (shorten [solver] fixed_step_s, or use method = \"auto\")"
            : options.method == SolverMethod::kRosenbrock
                ? "a parameter or command that is NaN or infinite, or a solver that diverged "
                  "(tighten the tolerances)"
                : "a parameter or command that is NaN or infinite, or a solver that diverged "
                  "(tighten the tolerances, or use method = \"rosenbrock\" for a stiff "
                  "parameter set)");
    // A solver diverging breaks any of the plant's bounds first: its own remedy follows the
    // plant's physical causes.
    if (const auto problem = plant.CheckState(s))
      throw SimulationError(
          TerminationStatus::kOutOfBounds, problem->what, time_s, plant, s,
          problem->hint + (options.method == SolverMethod::kRk4
                               ? "; or rk4's fixed_step_s too long for the dynamics "
                                 "(shorten it, or use method = \"auto\")"
                           : options.method == SolverMethod::kRosenbrock
                               ? "; or rosenbrock diverging: tighten the tolerances"
                               : "; or dopri5 diverging: tighten the tolerances, or use "
                                 "method = \"rosenbrock\" for a stiff parameter set"));
  }

  void CountStep(double time_s) {
    if (++counters.steps > options.max_steps)
      throw SimulationError(TerminationStatus::kTooMuchWork,
                            fmt::format("more than max_steps = {} steps", options.max_steps),
                            time_s, plant, x,
                            options.method == SolverMethod::kRk4
                                ? "too much work: a long run (raise [solver] max_steps), a "
                                  "fixed_step_s far below what the dynamics need, or an "
                                  "end-stop contact that is too stiff"
                            : options.method == SolverMethod::kRosenbrock
                                ? "too much work: a long run (raise [solver] max_steps), or an "
                                  "end-stop contact that is too stiff"
                                : "too much work: a long run (raise [solver] max_steps), a "
                                  "stiff parameter set that holds dopri5 to its stability limit "
                                  "(method = \"rosenbrock\" takes far fewer steps there), or an "
                                  "end-stop contact that is too stiff");
  }

  // Applies at once the reset of a command-dependent witness the command has made negative (a
  // held spool the command pulls off its stop).
  void ResetIfCommanded(const CommandLaw& law) {
    const auto ws = plant.witnesses(mode);
    for (std::size_t i = 0; i < ws.size(); ++i) {
      if (!ws[i].depends_on_command) continue;
      const int w = static_cast<int>(i);
      if (plant.WitnessValue(w, x, law.Command(t, x, mode), mode) >= 0.0) continue;
      mode = plant.Reset(w, x, mode);
      ++counters.spool_stop_events;
      dxdt_valid = false;
      spool_transient = true;
      return;
    }
  }

  // The closed-form spool's bounds on the next step: its response time after a command change,
  // and, while an underdamped spool rings above its tolerance, half its damped period, so that
  // the stages follow the oscillation in the flow rather than alias it (a spool at zeta = 0.01
  // was 135 nm off rk4 without it).
  void LimitStepForSpool(const CommandLaw& law) {
    if (spool_transient)
      suggested_step_s = std::min(suggested_step_s, closed_spool->response_time_s());
    if (mode == kSpoolFree && std::isfinite(closed_spool->half_damped_period_s()) &&
        closed_spool->RingingAmplitude_m(x, law.held_v) > spool_tolerance_m)
      suggested_step_s = std::min(suggested_step_s, closed_spool->half_damped_period_s());
  }

  // One accepted step from t toward at most t_limit (and, for rk4, the next output time).
  void TryStep(double t_limit, const CommandLaw& law) {
    auto system = [&](const StateVector& s, StateVector& d, double ts) { Rhs(law, s, d, ts); };
    t0 = t;
    x0 = x;
    if (options.method == SolverMethod::kRk4) {
      // rk4 has no interpolant of its own: land on outputs too, when there is a sink to take
      // them (without one the output time never advances). Outputs at t are out already.
      const double target = sink ? std::min(t_limit, NextOutputTime()) : t_limit;
      const double span_s = target - t;
      const double n = std::max(1.0, std::ceil(span_s / options.fixed_step_s - 1e-9));
      t1 = n == 1.0 ? target : t0 + span_s / n;
      rk4.do_step(system, x0, t0, x1, t1 - t0);
      CountStep(t0);
      return;
    }
    if (!dxdt_valid) {
      Rhs(law, x, dxdt, t);
      dxdt_valid = true;
    }
    dxdt0 = dxdt;
    if (options.method == SolverMethod::kRosenbrock) {
      // Its interpolant is good for locating a witness but not for a stiff state: land on the
      // outputs too, as rk4 does (outputs at t are out already).
      TryRosenbrockStep(sink ? std::min(t_limit, NextOutputTime()) : t_limit, law);
      return;
    }
    if (SpoolClosed(law)) LimitStepForSpool(law);
    spool_transient = false;
    for (;;) {
      const double remaining_s = t_limit - t;
      // Land exactly on t_limit; keep the controller's suggestion for the next interval.
      const bool last = suggested_step_s >= remaining_s * (1.0 - 1e-12);
      double dt = last ? remaining_s : suggested_step_s;
      double t_try = t;
      if (controlled.try_step(system, x0, dxdt0, t_try, x1, dxdt1, dt) == odeint::success) {
        CountStep(t0);
        t1 = last ? t_limit : t_try;
        if (SpoolClosed(law)) AdvanceSpool(law, x1, t1);
        if (!last || dt > suggested_step_s) suggested_step_s = dt;
        return;
      }
      Reject(dt);
    }
  }

  // A trial step refused by the error control: `dt` is the step to try next.
  void Reject(double dt) {
    ++counters.rejected_steps;
    suggested_step_s = dt;
    if (dt < options.min_step_s)
      throw SimulationError(
          TerminationStatus::kStepCollapse,
          fmt::format("the step size collapsed to {:.3g} s (min_step_s = {:g})", dt,
                      options.min_step_s),
          t, plant, x,
          "a discontinuity the model does not smooth, tolerances tighter than double precision "
          "allows, a stiff end-stop contact, or a [solver] min_step_s above the steps the run "
          "needs");
  }

  // One accepted rosenbrock step from (t0, x0), dxdt0 toward at most t_limit: one Jacobian, and
  // one df/dt where the right-hand side moves with time, serve its trials.
  void TryRosenbrockStep(double t_limit, const CommandLaw& law) {
    const auto rhs = [&](double ts, const StateVector& q, StateVector& d) { Rhs(law, q, d, ts); };
    ++counters.jacobian_evaluations;
    rosenbrock_jacobian = StateJacobian(plant, law, mode, t0, x0, dxdt0, integrated_states, atol,
                                        options.relative_tolerance, rhs);
    rosenbrock_held = ModeHeldStates();
    rosenbrock_dfdt.fill(0.0);
    if (law.varies() || plant.time_varying()) {
      // A forward difference over sqrt(eps) of a second (or of t, later on): references, commands
      // and force tables vary over milliseconds at the fastest, so its truncation is about 1e-5
      // of df/dt and its rounding 1e-8 of f; it stays inside the interval, short of a jump.
      const double delta_s =
          std::min(std::sqrt(std::numeric_limits<double>::epsilon()) * std::max(1.0, std::abs(t0)),
                   0.5 * (t_limit - t0));
      StateVector f_later;
      Rhs(law, x0, f_later, t0 + delta_s);
      for (std::size_t i = 0; i < integrated_states; ++i)
        rosenbrock_dfdt[i] = (f_later[i] - dxdt0[i]) / ((t0 + delta_s) - t0);
    }
    StateVector error;
    for (;;) {
      const double remaining_s = t_limit - t0;
      const bool last = suggested_step_s >= remaining_s * (1.0 - 1e-12);
      const double dt = last ? remaining_s : suggested_step_s;
      Rosenbrock4Step(rhs, integrated_states, t0, x0, dxdt0, rosenbrock_dfdt, rosenbrock_jacobian,
                      rosenbrock_held, dt, x1, error);
      const double norm = rosenbrock_checker.Norm(x0, error);
      // The Jacobian at x0 holds on x0's side of a kink (a contact starting or ending): a step
      // across one is shortened to a sliver, where its error is negligible. The error estimate
      // shares the Jacobian and misses it (a piston leaving its end stop read its velocity 90 %
      // off on the next output).
      if (norm <= 1.0 && dt > kink_step_s && CrossesKink()) {
        Reject(std::max(0.25 * dt, kink_step_s));
        continue;
      }
      if (norm <= 1.0) {
        CountStep(t0);
        t1 = last ? t_limit : t0 + dt;
        Rhs(law, x1, dxdt1, t1);
        const double next_s = rosenbrock_adjuster.increase_step(dt, norm, 0);
        if (!last || next_s > suggested_step_s) suggested_step_s = next_s;
        return;
      }
      Reject(rosenbrock_adjuster.decrease_step(dt, norm, 0));
    }
  }

  // The first witness event of the trial step before `until`, or {until, -1} when none.
  struct Event {
    double t_s;
    int witness;
  };
  Event FindEvent(const CommandLaw& law, double until) {
    Event first{until, -1};
    const auto ws = plant.witnesses(mode);
    for (std::size_t i = 0; i < ws.size(); ++i) {
      const double t_i = FindCrossing(law, static_cast<int>(i), ws[i], first.t_s);
      if (t_i < first.t_s) first = {t_i, static_cast<int>(i)};
    }
    return first;
  }

  // Where witness w goes from positive to non-positive before `until`, or `until`.
  double FindCrossing(const CommandLaw& law, int w, const WitnessInfo& info, double until) {
    const double tol = std::max(1e-15, 1e-12 * until);
    const StateVector xu = Interpolate(law, until);
    const auto value = [&](double s) {
      const StateVector xs = Interpolate(law, s);
      return plant.WitnessValue(w, xs, law.Command(s, xs, mode), mode);
    };
    // A spool in closed form may swing to its stop and back inside a step: its turning points
    // are found in closed form (the spool's witnesses are the plant's first, Plant::spool).
    if (w == 0 && mode == kSpoolFree && SpoolClosed(law) &&
        std::isfinite(closed_spool->half_damped_period_s())) {
      const auto contact = closed_spool->FirstContact(x0, law.held_v, until - t0);
      if (!contact) return until;
      const double from_s = t0 + contact->from_s, to_s = t0 + contact->to_s;
      return LocateRoot(value, from_s, value(from_s), to_s, value(to_s), tol);
    }
    if (info.depends_on_command) {
      if (!law.varies()) return until;
      const double gu = plant.WitnessValue(w, xu, law.Command(until, xu, mode), mode);
      if (gu >= 0.0) return until;
      return CrossingAfterStart(value, value(t0), until, gu, tol);
    }
    double gu = plant.WitnessValue(w, xu, 0.0, mode);
    double end = until;
    // A witness that turns back inside the step can graze zero between its ends: look at the
    // turning point, where its rate is zero.
    if (info.has_rate && gu >= 0.0) {
      const double rate0 = plant.WitnessRate(w, x0, mode);
      const double rate_u = plant.WitnessRate(w, xu, mode);
      if (rate0 < 0.0 && rate_u > 0.0) {
        const auto falling = [&](double s) {
          return -plant.WitnessRate(w, Interpolate(law, s), mode);
        };
        end = LocateRoot(falling, t0, -rate0, until, -rate_u, tol);
        gu = plant.WitnessValue(w, Interpolate(law, end), 0.0, mode);
      }
    }
    if (gu >= 0.0) return until;
    return CrossingAfterStart(value, plant.WitnessValue(w, x0, 0.0, mode), end, gu, tol);
  }

  // Where g goes from positive to non-positive on (t0, end], given g(end) < 0. A witness that is
  // not positive at the step's start (exactly zero on the stop a reset just left) does not
  // trigger there, which would recapture a spool at the instant it was released and make no
  // progress: its crossing is bracketed from the latest of the probes t0 + (end - t0) / 2^k that
  // finds it positive. One positive at no probe triggers at the smallest: the step still moves.
  template <class G>
  double CrossingAfterStart(G g, double g0, double end, double g_end, double tol) {
    if (g0 > 0.0) return LocateRoot(g, t0, g0, end, g_end, tol);
    double b = end, gb = g_end;
    for (int k = 1; k <= 40; ++k) {
      const double a = t0 + std::ldexp(end - t0, -k);
      if (a <= t0) break;
      const double ga = g(a);
      if (ga > 0.0) return LocateRoot(g, a, ga, b, gb, tol);
      b = a, gb = ga;
    }
    return b;
  }

  // Moves along the trial step to `until` (<= t1), emitting the outputs before it. `witness` >= 0:
  // that witness triggered there; `cut`: the input jumps there, so the step's end derivative is
  // not reused.
  void MoveTo(const CommandLaw& law, double until, int witness, bool cut) {
    const bool event = witness >= 0;
    EmitUpTo(until, law);
    x = StateAlongStep(law, until);
    t = until;
    if (event) {
      mode = plant.Reset(witness, x, mode);
      ++counters.spool_stop_events;
      // An inelastic impact stops the spool; it stays only if the command holds it there. A
      // command inside the stroke (the spool overshot its target) releases it at once.
      ResetIfCommanded(law);
    }
    if (event || cut || until < t1 || options.method == SolverMethod::kRk4) {
      dxdt_valid = false;
    } else {
      dxdt = dxdt1;
    }
    CheckHealthy(x, t);
  }

  // Moves to the end of the trial step, or to the first witness event inside it.
  void MoveToEventOrEnd(const CommandLaw& law) {
    const Event e = FindEvent(law, t1);
    MoveTo(law, e.t_s, e.witness, false);
  }
};

PlantIntegrator::PlantIntegrator(const Plant& plant, const SolverOptions& options,
                                 const StateVector& absolute_tolerance, const StateVector& x0,
                                 std::size_t state_count, double output_step_s, OutputSink sink)
    : impl_(std::make_unique<Impl>(plant, options, absolute_tolerance, x0, state_count,
                                   output_step_s, std::move(sink))) {
  impl_->CheckHealthy(x0, 0.0);
  impl_->mode = plant.InitialMode(impl_->x);
}

PlantIntegrator::~PlantIntegrator() = default;

void PlantIntegrator::AdvanceTo(double t_end, const CommandLaw& law, bool law_jumped) {
  Impl& s = *impl_;
  if (law_jumped) {
    s.dxdt_valid = false;
    s.spool_transient = true;
  }
  s.ResetIfCommanded(law);
  while (s.t < t_end - s.time_epsilon_s) {
    s.EmitNow(law);
    s.TryStep(t_end, law);
    s.MoveToEventOrEnd(law);
  }
  s.t = std::max(s.t, t_end);  // absorb the rounding of the last step onto the boundary
}

void PlantIntegrator::RunSampled(double t_end, SampledInput& input) {
  Impl& s = *impl_;
  const double period_s = input.period_s;
  long k = 0;
  CommandLaw law;
  bool stable = false;  // the last sample left the command unchanged
  // Runs sample k at the current state; returns whether the command changed.
  auto sample_here = [&]() {
    const double u = input.sample(k, s.x);
    ++s.counters.controller_samples;
    const bool changed = k == 0 || u != law.held_v;
    ++k;
    stable = !changed;
    if (changed) s.spool_transient = true;
    // In closed form the spool's derivatives are not stepped, and the rest do not see the command.
    if (changed && s.dxdt_valid && !s.SpoolClosed(law))
      s.plant.ShiftDerivativeForCommand(s.dxdt, law.held_v, u, s.mode);
    law.held_v = u;
    s.ResetIfCommanded(law);
  };
  const auto sample_time = [&](long i) { return static_cast<double>(i) * period_s; };
  while (s.t < t_end - s.time_epsilon_s) {
    if (sample_time(k) <= s.t + s.time_epsilon_s) sample_here();
    s.EmitNow(law);
    // Step past the next sample only while the command is steady and not known to change there:
    // the samples inside the step then read the interpolant, and the first one that changes the
    // command cuts the step.
    const double t_next = sample_time(k);
    const auto known = input.next_command();
    const bool speculate =
        s.options.method == SolverMethod::kDopri5 && stable && !(known && *known != law.held_v);
    s.TryStep(speculate ? t_end : std::min(t_end, t_next), law);
    const Impl::Event event = s.FindEvent(law, s.t1);
    const double t_event = event.t_s;
    bool cut = false;
    while (!cut && sample_time(k) < t_event - s.time_epsilon_s) {
      const double t_k = sample_time(k);
      s.EmitUpTo(t_k, law);
      const double u = input.sample(k, s.StateAlongStep(law, t_k));
      ++s.counters.controller_samples;
      ++k;
      if (u != law.held_v) {
        cut = true;
        s.MoveTo(law, t_k, -1, true);
        law.held_v = u;
        stable = false;
        s.spool_transient = true;
        s.ResetIfCommanded(law);
      }
    }
    if (!cut) s.MoveTo(law, t_event, event.witness, false);
  }
  s.t = std::max(s.t, t_end);
  s.EmitNow(law);
}

void PlantIntegrator::EmitPending(const CommandLaw& law) { impl_->EmitNow(law); }

double PlantIntegrator::time_s() const { return impl_->t; }
const StateVector& PlantIntegrator::state() const { return impl_->x; }
PlantMode PlantIntegrator::mode() const { return impl_->mode; }
const SolverCounters& PlantIntegrator::counters() const { return impl_->counters; }
SolverCounters& PlantIntegrator::counters() { return impl_->counters; }

}  // namespace hydroservo
