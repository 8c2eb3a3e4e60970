#include "study/tuning.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>
#include <nlopt.hpp>

#include "linear/frequency_response.h"
#include "linear/pole_placement.h"
#include "model/linearize.h"
#include "simulation/metrics.h"
#include "study/compare.h"

namespace hydroservo {
namespace {

double Itae(const SignalLog& log) {
  const auto t = log.Column("t_s"), r = log.Column("reference_m"), y = log.Column("position_m");
  double sum = 0.0;
  for (std::size_t i = 1; i < t.size(); ++i)
    sum += t[i] * std::abs(r[i] - y[i]) * (t[i] - t[i - 1]);
  return sum;
}

struct Problem {
  const Scenario* base;
  const TuningOptions* options;
  ControllerOptions start;  // the design the gains scale: pd_ or pid_microcontroller
  double kp0, ki0, kd0;
  double initial_step_itae = 0.0, initial_press_itae = 0.0;
  int evaluations = 0;
  bool integral;

  // Gains from the search variables: log factors of the initial ones.
  void Gains(const std::vector<double>& x, double* kp, double* ki, double* kd) const {
    *kp = kp0 * std::exp(x[0]);
    *kd = kd0 * std::exp(x[1]);
    *ki = integral ? ki0 * std::exp(x[2]) : 0.0;
  }

  // The start's controller with these gains: what the run and the written scenario hold.
  ControllerOptions Controller(double kp, double ki, double kd) const {
    ControllerOptions c = start;
    if (auto* pd = std::get_if<MicrocontrollerPdOptions>(&c)) {
      pd->kp_v_per_m = kp;
      pd->kd_v_s_per_m = kd;
    } else {
      auto& law = std::get<MicrocontrollerLawOptions>(c).law;
      law.kp_v_per_m = kp;
      law.ki_v_per_m_s = ki;
      law.kd_v_s_per_m = kd;
    }
    return c;
  }

  std::pair<double, double> Itaes(double kp, double ki, double kd) {
    ++evaluations;
    Scenario step = *base, press = *base;
    step.controller = press.controller = Controller(kp, ki, kd);
    const PressStrokeShape shape;
    press.reference = Reference::PressStroke(shape);
    press.initial_state = {};
    press.initial_state.Set("position_m", shape.start);
    press.duration_s = press.reference.breakpoints_s().back() + 0.5;
    try {
      return {Itae(Simulate(step).signals), Itae(Simulate(press).signals)};
    } catch (const std::exception&) {
      return {1e9, 1e9};  // a diverging run is as bad as can be
    }
  }
};

double Objective(const std::vector<double>& x, std::vector<double>&, void* data) {
  auto* p = static_cast<Problem*>(data);
  double kp, ki, kd;
  p->Gains(x, &kp, &ki, &kd);
  const auto [step, press] = p->Itaes(kp, ki, kd);
  return step / p->initial_step_itae + press / p->initial_press_itae;
}

// Margin floor minus margin (<= 0 when met); data is the problem, the margin picked by `phase`.
template <bool phase>
double MarginConstraint(const std::vector<double>& x, std::vector<double>&, void* data) {
  auto* p = static_cast<Problem*>(data);
  double kp, ki, kd;
  p->Gains(x, &kp, &ki, &kd);
  const LoopCheck c = CheckLoop(*p->base, kp, ki, kd);
  // An unstable closed loop violates both, by more than any margin of -1 would.
  const double gm = c.closed_loop_stable ? c.margins.gain_margin_db() : -1.0;
  const double pm = c.closed_loop_stable ? c.margins.phase_margin_deg() : -1.0;
  return phase ? p->options->min_phase_margin_deg - std::min(pm, 180.0)
               : p->options->min_gain_margin_db - std::min(gm, 100.0);
}

}  // namespace

void TuningOptions::Validate() const {
  if (controller != "pd" && controller != "pid")
    throw std::invalid_argument(fmt::format("--controller {}: tuning takes pd or pid", controller));
  if (!(min_gain_margin_db >= 0.0))
    throw std::invalid_argument("--min-gain-margin-db must be >= 0");
  if (!(min_phase_margin_deg >= 0.0 && min_phase_margin_deg < 90.0))
    throw std::invalid_argument("--min-phase-margin-deg must be in [0, 90)");
  if (max_evaluations < 10) throw std::invalid_argument("--max-evaluations must be >= 10");
}

LoopCheck CheckLoop(const Scenario& base, double kp, double ki, double kd) {
  const Linearization lin = Linearize(base.RequirePaperPlant("tune"), {});
  double period = 0.0, filter_s = 0.0;
  int delay = 0;
  if (const auto* m = std::get_if<MicrocontrollerPdOptions>(&base.controller))
    period = m->sample_period_s, delay = m->delay_samples,
    filter_s = m->derivative_filter_time_constant_s;
  if (const auto* m = std::get_if<MicrocontrollerLawOptions>(&base.controller))
    period = m->sample_period_s, delay = m->delay_samples,
    filter_s = m->derivative_filter_time_constant_s;
  const double tau = (delay + 0.5) * period;
  LoopCheck c;
  // The loop the search simulates: the velocity through the controller's first-order filter.
  c.loop = LoopTransfer({kp, ki, kd, filter_s}, lin.full);
  if (tau > 0.0)
    c.loop =
        Series(c.loop, TransferFunction(Polynomial({-tau / 2, 1.0}), Polynomial({tau / 2, 1.0})));
  c.margins = ComputeMargins(c.loop);
  c.closed_loop_stable = Feedback(c.loop).IsStable();
  return c;
}

namespace {

// Each constraint the tuned loop fails, with its value and floor; empty when all hold.
std::string Infeasibility(const TuningResult& r, const TuningOptions& o) {
  if (!r.closed_loop_stable) return "the linearized closed loop is unstable";
  std::string out;
  if (r.gain_margin_db < o.min_gain_margin_db - kMarginToleranceDbOrDeg)
    out = fmt::format("gain margin {:.4g} dB is below the floor {:g} dB", r.gain_margin_db,
                      o.min_gain_margin_db);
  if (r.phase_margin_deg < o.min_phase_margin_deg - kMarginToleranceDbOrDeg)
    out += fmt::format("{}phase margin {:.4g} deg is below the floor {:g} deg",
                       out.empty() ? "" : "; ", r.phase_margin_deg, o.min_phase_margin_deg);
  return out;
}

}  // namespace

TuningResult Tune(const Scenario& base, const TuningOptions& o) {
  o.Validate();
  base.RequirePaperPlant("tune");  // its starting design and margins are the paper plant's
  Problem p;
  p.base = &base;
  p.options = &o;
  p.integral = o.controller == "pid";
  // pd: the paper's PD in the base's microcontroller, as pd_microcontroller runs it (no
  // feedforward, which that kind has no key for); pid: the designed PID with its feedforward.
  p.start = ControllerFor(o.controller, base);
  double feedforward = 0.0;
  if (const auto* pd = std::get_if<MicrocontrollerPdOptions>(&p.start)) {
    p.kp0 = pd->kp_v_per_m, p.ki0 = 0.0, p.kd0 = pd->kd_v_s_per_m;
  } else {
    const LawOptions& law = std::get<MicrocontrollerLawOptions>(p.start).law;
    p.kp0 = law.kp_v_per_m, p.ki0 = law.ki_v_per_m_s, p.kd0 = law.kd_v_s_per_m;
    feedforward = law.velocity_feedforward_v_s_per_m;
  }
  const auto [step0, press0] = p.Itaes(p.kp0, p.ki0, p.kd0);
  p.initial_step_itae = step0;
  p.initial_press_itae = press0;
  const unsigned n = p.integral ? 3 : 2;
  nlopt::opt opt(nlopt::LN_COBYLA, n);
  opt.set_lower_bounds(std::vector<double>(n, -3.0));  // gains within a factor e^3 = 20
  opt.set_upper_bounds(std::vector<double>(n, 3.0));
  opt.set_min_objective(Objective, &p);
  opt.add_inequality_constraint(MarginConstraint<false>, &p, kMarginToleranceDbOrDeg);
  opt.add_inequality_constraint(MarginConstraint<true>, &p, kMarginToleranceDbOrDeg);
  opt.set_maxeval(o.max_evaluations);
  opt.set_xtol_rel(1e-3);
  opt.set_initial_step(0.5);
  std::vector<double> x(n, 0.0);
  double best = 2.0;
  TuningResult r{};
  try {
    const nlopt::result status = opt.optimize(x, best);
    r.message = status == nlopt::MAXEVAL_REACHED ? "the evaluation limit was reached"
                                                 : "the search converged";
  } catch (const std::exception& e) {
    r.message = fmt::format("the search stopped: {}", e.what());
  }
  p.Gains(x, &r.kp_v_per_m, &r.ki_v_per_m_s, &r.kd_v_s_per_m);
  r.initial_kp = p.kp0;
  r.initial_ki = p.ki0;
  r.initial_kd = p.kd0;
  r.velocity_feedforward_v_s_per_m = feedforward;
  r.tuned = base;
  r.tuned.controller = p.Controller(r.kp_v_per_m, r.ki_v_per_m_s, r.kd_v_s_per_m);
  r.objective = best;
  r.initial_objective = 2.0;
  const LoopCheck c = CheckLoop(base, r.kp_v_per_m, r.ki_v_per_m_s, r.kd_v_s_per_m);
  r.gain_margin_db = c.margins.gain_margin_db();
  r.phase_crossover_rad_s = c.margins.phase_crossover_rad_s();
  r.phase_margin_deg = c.margins.phase_margin_deg();
  r.gain_crossover_rad_s = c.margins.gain_crossover_rad_s();
  r.closed_loop_stable = c.closed_loop_stable;
  r.infeasibility = Infeasibility(r, o);
  r.feasible = r.infeasibility.empty();
  if (!r.feasible)  // not "converged": COBYLA stops on its step, feasible or not
    r.message =
        "no feasible gains: the search ended outside the constraints, with each gain kept within "
        "a factor of 20 of the starting design";
  r.evaluations = p.evaluations;
  return r;
}

}  // namespace hydroservo
