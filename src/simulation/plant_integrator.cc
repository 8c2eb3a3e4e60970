#include "simulation/plant_integrator.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "model/spool_valve.h"
#include "simulation/bdf_stepper.h"
#include "simulation/dopri5_stepper.h"
#include "simulation/locate_root.h"
#include "simulation/plant_system.h"
#include "simulation/rk4_stepper.h"
#include "simulation/rosenbrock_stepper.h"
#include "simulation/simulation_error.h"
#include "simulation/stepper.h"

namespace hydroservo {
namespace {

std::unique_ptr<Stepper> MakeStepper(const SolverOptions& options, const StateVector& atol,
                                     std::size_t state_count, double output_step_s) {
  switch (options.method) {
    case SolverMethod::kBdf:
      return MakeBdfStepper(options, atol, state_count);
    case SolverMethod::kRk4:
      return MakeRk4Stepper(options.fixed_step_s, state_count);
    case SolverMethod::kRosenbrock:
      // The longest step across a kink: a ten-thousandth of the output step (min_step_s if
      // longer).
      return MakeRosenbrockStepper(options, atol, state_count,
                                   std::max(1e-4 * output_step_s, options.min_step_s));
    case SolverMethod::kDopri5:
    case SolverMethod::kAuto:  // resolved before a run; a caller that leaves it gets dopri5
      break;
  }
  return MakeDopri5Stepper(options, atol, state_count);
}

}  // namespace

struct PlantIntegrator::Impl {
  Impl(const Plant& plant_in, const SolverOptions& options_in, const StateVector& atol,
       const StateVector& x0, std::size_t state_count, double output_step_in, OutputSink sink_in)
      : plant(plant_in),
        options(options_in),
        stepper(MakeStepper(options_in, atol, state_count, output_step_in)),
        x(x0),
        output_step_s(output_step_in),
        time_epsilon_s(1e-9 * output_step_in),
        sink(std::move(sink_in)) {
    system.plant = &plant_in;
    system.integrated_states = state_count;
    system.counters = &counters;
    // The method that runs (SolverCounters::method is never kAuto): MakeStepper's.
    counters.method =
        options_in.method == SolverMethod::kAuto ? SolverMethod::kDopri5 : options_in.method;
    const SpoolValve* spool = plant_in.spool();
    // FindCrossing takes the free mode's witness 0 for the spool's stop (Plant::spool): a plant
    // that breaks that contract has its spool stepped, which is always right.
    if (options_in.spool_in_closed_form && options_in.method == SolverMethod::kDopri5 && spool &&
        plant_in.witnesses(kSpoolFree).data() == spool->witnesses(kSpoolFree).data()) {
      const auto i = static_cast<std::size_t>(spool->position_index());
      system.closed_spool = spool;
      system.spool_states = {i, i + 1};
    }
  }

  const Plant& plant;
  const SolverOptions options;
  std::unique_ptr<Stepper> stepper;
  PlantSystem system;  // the law, the mode and the step's start of the interval
  StepWindow w;        // the last accepted trial step
  double t = 0.0;
  StateVector x;
  StateVector dxdt{};
  bool dxdt_valid = false;
  // The next step starts on the trajectory the last one ended on (StepStart::continues).
  bool continues = false;
  // The held command jumped or the spool left its stop (StepStart::command_jumped).
  bool command_jumped = true;
  double output_step_s;
  double time_epsilon_s;
  long next_output = 0;
  SolverCounters counters;
  PowerTerms work_j{};
  PowerTerms power_w{};      // the power terms at t, when power_valid
  bool power_valid = false;  // false after the state jumped (a reset)
  OutputSink sink;

  PlantMode mode() const { return system.mode; }
  double NextOutputTime() const { return static_cast<double>(next_output) * output_step_s; }

  // The state the run takes at s in the trial step, and the trajectory witnesses are located on.
  StateVector StateAlongStep(double s) { return s >= w.t1 ? w.x1 : stepper->StateAt(system, w, s); }
  StateVector Interpolate(double s) {
    return s >= w.t1 ? w.x1 : stepper->TrajectoryAt(system, w, s);
  }

  // Emits the grid outputs before `to` (not within rounding of it) along the trial step.
  void EmitUpTo(double to, const CommandLaw& law) { EmitBelow(to - time_epsilon_s, law, true); }
  // Emits the outputs at the current time (within rounding) and before it.
  void EmitNow(const CommandLaw& law) { EmitBelow(t + time_epsilon_s, law, false); }
  void EmitBelow(double limit, const CommandLaw& law, bool along_step) {
    if (!sink) return;
    while (NextOutputTime() < limit) {
      const double t_out = NextOutputTime();
      sink(t_out, along_step ? StateAlongStep(t_out) : x, mode(), law);
      ++next_output;
    }
  }

  void CheckHealthy(const StateVector& s, double time_s) const {
    for (std::size_t i = 0; i < system.integrated_states; ++i)
      if (!std::isfinite(s[i]))
        throw SimulationError(TerminationStatus::kNonFiniteState, "the state is not finite", time_s,
                              plant, s, std::string(stepper->hints().non_finite));
    // A solver diverging breaks any of the plant's bounds first: its own remedy follows the
    // plant's physical causes.
    if (const auto problem = plant.CheckState(s))
      throw SimulationError(TerminationStatus::kOutOfBounds, problem->what, time_s, plant, s,
                            problem->hint + std::string(stepper->hints().out_of_bounds));
  }

  void CheckStepCount() const {
    if (counters.steps > options.max_steps)
      throw SimulationError(TerminationStatus::kTooMuchWork,
                            fmt::format("more than max_steps = {} steps", options.max_steps), w.t0,
                            plant, x, std::string(stepper->hints().too_much_work));
  }

  // The right-hand side changes at t (a new law, a reset): no derivative or step carries over.
  void Restart() {
    power_valid = false;
    dxdt_valid = false;
    continues = false;
    command_jumped = true;
  }

  // Applies at once the reset of a command-dependent witness the command has made negative (a
  // held spool the command pulls off its stop).
  void ResetIfCommanded(const CommandLaw& law) {
    const auto ws = plant.witnesses(mode());
    for (std::size_t i = 0; i < ws.size(); ++i) {
      if (!ws[i].depends_on_command) continue;
      const int w_i = static_cast<int>(i);
      if (plant.WitnessValue(w_i, x, law.Command(t, x, mode()), mode()) >= 0.0) continue;
      system.mode = plant.Reset(w_i, x, mode());
      ++counters.spool_stop_events;
      Restart();
      return;
    }
  }

  // One accepted step from t toward at most t_limit (and the next output time, for a stepper
  // that lands on them: outputs at t are out already).
  void TryStep(double t_limit) {
    w.t0 = t;
    w.x0 = x;
    system.step_start_s = t;
    if (stepper->lands_on_outputs() && sink) t_limit = std::min(t_limit, NextOutputTime());
    if (stepper->has_end_derivatives()) {
      if (!dxdt_valid) {
        system(t, x, dxdt);
        dxdt_valid = true;
      }
      w.dxdt0 = dxdt;
    }
    stepper->TryStep(system, w, t_limit, {continues, command_jumped});
    command_jumped = false;
    CheckStepCount();
  }

  // The first witness event of the trial step before `until`, or {until, -1} when none.
  struct Event {
    double t_s;
    int witness;
  };
  Event FindEvent(const CommandLaw& law, double until) {
    Event first{until, -1};
    const auto ws = plant.witnesses(mode());
    for (std::size_t i = 0; i < ws.size(); ++i) {
      const double t_i = FindCrossing(law, static_cast<int>(i), ws[i], first.t_s);
      if (t_i < first.t_s) first = {t_i, static_cast<int>(i)};
    }
    return first;
  }

  // Where witness `witness` goes from positive to non-positive before `until`, or `until`.
  double FindCrossing(const CommandLaw& law, int witness, const WitnessInfo& info, double until) {
    const PlantMode m = mode();
    const double tol = std::max(1e-15, 1e-12 * until);
    const StateVector xu = Interpolate(until);
    const auto value = [&](double s) {
      const StateVector xs = Interpolate(s);
      return plant.WitnessValue(witness, xs, law.Command(s, xs, m), m);
    };
    // A spool in closed form may swing to its stop and back inside a step: its turning points
    // are found in closed form (the spool's witnesses are the plant's first, Plant::spool).
    if (witness == 0 && m == kSpoolFree && system.SpoolClosed() &&
        std::isfinite(system.closed_spool->half_damped_period_s())) {
      const auto contact = system.closed_spool->FirstContact(w.x0, law.held_v, until - w.t0);
      if (!contact) return until;
      const double from_s = w.t0 + contact->from_s, to_s = w.t0 + contact->to_s;
      return LocateRoot(value, from_s, value(from_s), to_s, value(to_s), tol);
    }
    if (info.depends_on_command) {
      if (!law.varies()) return until;
      const double gu = plant.WitnessValue(witness, xu, law.Command(until, xu, m), m);
      if (gu >= 0.0) return until;
      return CrossingAfterStart(value, value(w.t0), until, gu, tol);
    }
    double gu = plant.WitnessValue(witness, xu, 0.0, m);
    double end = until;
    // A witness that turns back inside the step can graze zero between its ends: look at the
    // turning point, where its rate is zero.
    if (info.has_rate && gu >= 0.0) {
      const double rate0 = plant.WitnessRate(witness, w.x0, m);
      const double rate_u = plant.WitnessRate(witness, xu, m);
      if (rate0 < 0.0 && rate_u > 0.0) {
        const auto falling = [&](double s) {
          return -plant.WitnessRate(witness, Interpolate(s), m);
        };
        end = LocateRoot(falling, w.t0, -rate0, until, -rate_u, tol);
        gu = plant.WitnessValue(witness, Interpolate(end), 0.0, m);
      }
    }
    if (gu >= 0.0) return until;
    return CrossingAfterStart(value, plant.WitnessValue(witness, w.x0, 0.0, m), end, gu, tol);
  }

  // Where g goes from positive to non-positive on (t0, end], given g(end) < 0. A witness that is
  // not positive at the step's start (exactly zero on the stop a reset just left) does not
  // trigger there, which would recapture a spool at the instant it was released and make no
  // progress: its crossing is bracketed from the latest of the probes t0 + (end - t0) / 2^k that
  // finds it positive. One positive at no probe triggers at the smallest: the step still moves.
  // This rule is the driver's, whatever the stepper.
  template <class G>
  double CrossingAfterStart(G g, double g0, double end, double g_end, double tol) {
    const double t0 = w.t0;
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
    const StateVector x_until = StateAlongStep(until);
    AccumulateWork(until, x_until);
    x = x_until;
    t = until;
    if (event) {
      power_valid = false;
      system.mode = plant.Reset(witness, x, mode());
      ++counters.spool_stop_events;
      // An inelastic impact stops the spool; it stays only if the command holds it there. A
      // command inside the stroke (the spool overshot its target) releases it at once.
      ResetIfCommanded(law);
    }
    continues = !(event || cut || until < w.t1);
    dxdt_valid = continues && stepper->has_end_derivatives();
    if (dxdt_valid) dxdt = w.dxdt1;
    CheckHealthy(x, t);
  }

  // Adds Simpson's rule for the power terms over [t, until] along the trial step.
  void AccumulateWork(double until, const StateVector& x_until) {
    if (!(until > t)) return;
    if (!power_valid) power_w = plant.Powers(t, x, mode());
    const double mid_s = 0.5 * (t + until);
    const PowerTerms mid_w = plant.Powers(mid_s, StateAlongStep(mid_s), mode());
    const PowerTerms end_w = plant.Powers(until, x_until, mode());
    const double sixth_s = (until - t) / 6.0;
    for (std::size_t i = 0; i < work_j.size(); ++i)
      work_j[i] += sixth_s * (power_w[i] + 4.0 * mid_w[i] + end_w[i]);
    power_w = end_w;
    power_valid = true;
  }

  // Moves to the end of the trial step, or to the first witness event inside it.
  void MoveToEventOrEnd(const CommandLaw& law) {
    const Event e = FindEvent(law, w.t1);
    MoveTo(law, e.t_s, e.witness, false);
  }
};

PlantIntegrator::PlantIntegrator(const Plant& plant, const SolverOptions& options,
                                 const StateVector& absolute_tolerance, const StateVector& x0,
                                 std::size_t state_count, double output_step_s, OutputSink sink)
    : impl_(std::make_unique<Impl>(plant, options, absolute_tolerance, x0, state_count,
                                   output_step_s, std::move(sink))) {
  impl_->CheckHealthy(x0, 0.0);
  impl_->system.mode = plant.InitialMode(impl_->x);
}

PlantIntegrator::~PlantIntegrator() = default;

void PlantIntegrator::AdvanceTo(double t_end, const CommandLaw& law, bool law_jumped) {
  Impl& s = *impl_;
  s.system.law = &law;
  if (law_jumped) s.Restart();
  s.ResetIfCommanded(law);
  while (s.t < t_end - s.time_epsilon_s) {
    s.EmitNow(law);
    s.TryStep(t_end);
    s.MoveToEventOrEnd(law);
  }
  s.t = std::max(s.t, t_end);  // absorb the rounding of the last step onto the boundary
}

void PlantIntegrator::RunSampled(double t_end, SampledInput& input) {
  Impl& s = *impl_;
  const double period_s = input.period_s();
  // "Now" must stay far finer than the samples too: an output step a million periods long would
  // otherwise take a sample for the present one (a step collapsing backwards).
  s.time_epsilon_s = std::min(s.time_epsilon_s, 1e-9 * period_s);
  long k = 0;
  CommandLaw law;
  s.system.law = &law;
  bool unchanged = false;  // the last sample left the command unchanged
  // Runs sample k at the current state.
  auto sample_here = [&]() {
    const double u = input.Sample(k, s.x, s.mode());
    ++s.counters.controller_samples;
    const bool changed = k == 0 || u != law.held_v;
    ++k;
    unchanged = !changed;
    if (changed) s.command_jumped = true;
    // In closed form the spool's derivatives are not stepped, and the rest do not see the command.
    if (changed && s.dxdt_valid && !s.system.SpoolClosed())
      s.plant.ShiftDerivativeForCommand(s.dxdt, law.held_v, u, s.mode());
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
    const auto known = input.NextCommand();
    const bool speculate =
        s.stepper->spans_samples() && unchanged && !(known && *known != law.held_v);
    s.TryStep(speculate ? t_end : std::min(t_end, t_next));
    const Impl::Event event = s.FindEvent(law, s.w.t1);
    const double t_event = event.t_s;
    bool cut = false;
    while (!cut && sample_time(k) < t_event - s.time_epsilon_s) {
      const double t_k = sample_time(k);
      s.EmitUpTo(t_k, law);
      const double u = input.Sample(k, s.StateAlongStep(t_k), s.mode());
      ++s.counters.controller_samples;
      ++k;
      if (u != law.held_v) {
        cut = true;
        s.MoveTo(law, t_k, -1, true);
        law.held_v = u;
        unchanged = false;
        s.command_jumped = true;
        s.ResetIfCommanded(law);
      }
    }
    if (!cut) s.MoveTo(law, t_event, event.witness, false);
  }
  s.t = std::max(s.t, t_end);
  s.EmitNow(law);
}

void PlantIntegrator::EmitPending(const CommandLaw& law) { impl_->EmitNow(law); }

const PowerTerms& PlantIntegrator::work_j() const { return impl_->work_j; }
double PlantIntegrator::time_s() const { return impl_->t; }
const StateVector& PlantIntegrator::state() const { return impl_->x; }
PlantMode PlantIntegrator::mode() const { return impl_->mode(); }
const SolverCounters& PlantIntegrator::counters() const { return impl_->counters; }
SolverCounters& PlantIntegrator::counters() { return impl_->counters; }

}  // namespace hydroservo
