#include "study/tuning.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

#include <fmt/format.h>
#include <nlopt.hpp>

#include "control/firmware_gains.h"
#include "linear/frequency_response.h"
#include "linear/pole_placement.h"
#include "linear/sampled_loop.h"
#include "model/plant_kinds.h"
#include "model/signal_names.h"
#include "simulation/controller_descriptors.h"
#include "simulation/metrics.h"
#include "simulation/scenario_firmware.h"
#include "simulation/simulation_error.h"
#include "study/compare.h"

namespace hydroservo {
namespace {

// Each gain may move within this log factor of its start: e^3 = 20.
constexpr double kLogRange = 3.0;
// A force loop started without an integral starts it at this many times Kp per second: the
// example press's ratio (5e-3 / 5e-4).
constexpr double kForceIntegralPerS = 10.0;

double PositionItae(const SignalLog& log) {
  const auto t = log.Column(signal_name::kTimeS), r = log.Column(signal_name::kReferenceM),
             y = log.Column(signal_name::kPositionM);
  double sum = 0.0;
  for (std::size_t i = 1; i < t.size(); ++i)
    sum += t[i] * std::abs(r[i] - y[i]) * (t[i] - t[i - 1]);
  return sum;
}

// The press's force window: from contact (the cycle's own rule on the true signals: the piston
// force reaches contact_force_n or the position press_position_m) for window_s.
struct ForceWindow {
  double setpoint_n, contact_force_n, press_position_m, window_s;
};

std::optional<double> ContactTime(const SignalLog& log, const ForceWindow& w) {
  const auto t = log.Column(signal_name::kTimeS), f = log.Column(signal_name::kPistonForceN),
             x = log.Column(signal_name::kPositionM);
  for (std::size_t i = 0; i < t.size(); ++i)
    if (f[i] >= w.contact_force_n || x[i] >= w.press_position_m) return t[i];
  return std::nullopt;
}

// sum (t - t_c) |F_set - F| dt over the window (N s^2).
double ForceItae(const SignalLog& log, const ForceWindow& w) {
  const std::optional<double> contact = ContactTime(log, w);
  if (!contact) return std::numeric_limits<double>::infinity();
  const auto t = log.Column(signal_name::kTimeS), f = log.Column(signal_name::kPistonForceN);
  double sum = 0.0;
  for (std::size_t i = 1; i < t.size(); ++i)
    if (t[i] > *contact && t[i] <= *contact + w.window_s)
      sum += (t[i] - *contact) * std::abs(w.setpoint_n - f[i]) * (t[i] - t[i - 1]);
  return sum;
}

bool IsPid(const ControllerOptions& c) {
  if (const auto* l = std::get_if<MicrocontrollerLawOptions>(&c))
    return l->law.kind == LawKind::kPid;
  if (const auto* l = std::get_if<ContinuousLawOptions>(&c)) return l->law.kind == LawKind::kPid;
  return false;
}

// "pd" or "pid": given, or the base controller's family.
std::string PositionFamily(const Scenario& base, const std::string& given) {
  if (!given.empty()) return given;
  const ControllerOptions& c = base.controller;
  const std::optional<PositionGains> loop = PositionGainsOf(c);
  if (!loop)
    throw std::invalid_argument(fmt::format(
        "tune: [controller] kind = \"{}\" has no PD or PID gains to tune; give --controller pd "
        "or pid to tune one in its place",
        ControllerKind(c)));
  return loop->integral ? "pid" : "pd";
}

// The base's timing, firmware and limits with the family's gains: the base's own gains where it
// has them (the file's), the design's where it has none.
ControllerOptions PositionStart(const Scenario& base, const std::string& family) {
  const ControllerOptions& c = base.controller;
  const bool pid = family == "pid";
  if (const auto* p = std::get_if<PressCycleOptions>(&c)) {
    PressCycleOptions s = *p;
    if (!pid) s.ki_v_per_m_s = 0.0;
    if (pid && s.ki_v_per_m_s == 0.0) s.ki_v_per_m_s = LawOptions{}.ki_v_per_m_s;
    return s;
  }
  if (!pid) {
    if (std::holds_alternative<MicrocontrollerPdOptions>(c) ||
        std::holds_alternative<ContinuousPdOptions>(c))
      return c;
    if (const auto* l = std::get_if<MicrocontrollerLawOptions>(&c); l && IsPid(c)) {
      MicrocontrollerPdOptions pd;
      pd.kp_v_per_m = l->law.kp_v_per_m;
      pd.kd_v_s_per_m = l->law.kd_v_s_per_m;
      pd.output_limit_v = l->law.output_limit_v;
      pd.timing() = l->timing();
      pd.firmware = l->firmware;
      return pd;
    }
    if (const auto* l = std::get_if<ContinuousLawOptions>(&c)) {
      // A continuous loop stays continuous: another law (sliding mode) gives way to the
      // paper's PD gains, as a sampled one gives way to the sampled PD's.
      ContinuousPdOptions pd;
      if (IsPid(c)) pd = {l->law.kp_v_per_m, l->law.kd_v_s_per_m, 0.0};
      pd.output_limit_v = l->law.output_limit_v;
      return pd;
    }
    return ControllerFor("pd", base);
  }
  if (IsPid(c)) return c;
  MicrocontrollerLawOptions designed =
      std::get<MicrocontrollerLawOptions>(ControllerFor("pid", base));
  if (const auto* l = std::get_if<ContinuousLawOptions>(&c)) {  // continuous, not a PID
    designed.law.output_limit_v = l->law.output_limit_v;
    return ContinuousLawOptions{designed.law};
  }
  if (const auto* pd = std::get_if<MicrocontrollerPdOptions>(&c)) {
    designed.law.kp_v_per_m = pd->kp_v_per_m;
    designed.law.kd_v_s_per_m = pd->kd_v_s_per_m;
    designed.law.output_limit_v = pd->output_limit_v;
    designed.firmware = pd->firmware;
    if (pd->firmware) designed.law.velocity_feedforward_v_s_per_m = 0.0;  // the firmware has none
    return designed;
  }
  if (const auto* pd = std::get_if<ContinuousPdOptions>(&c)) {
    designed.law.kp_v_per_m = pd->kp_v_per_m;
    designed.law.kd_v_s_per_m = pd->kd_v_s_per_m;
    designed.law.output_limit_v = pd->output_limit_v;
    return ContinuousLawOptions{designed.law};
  }
  return designed;
}

// What the position runs simulate for a controller of the start's form.
ControllerOptions RunController(const ControllerOptions& c) {
  if (const auto* p = std::get_if<PressCycleOptions>(&c)) return ApproachLaw(*p);
  return c;
}

// The sampled law's options of a controller, for the firmware's formats; null without firmware.
std::optional<MicrocontrollerLawOptions> FirmwareLawOf(const ControllerOptions& c) {
  std::optional<MicrocontrollerLawOptions> law = FirmwareLaw(c);
  if (law && !law->firmware) law.reset();
  return law;
}

// A sampled controller's clock as its loop sees it; period 0: continuous, the true velocity, no
// delay.
struct Timing {
  double period_s = 0.0;
  int delay_samples = 0;
  double filter_s = 0.0;
};

Timing TimingOf(const ControllerOptions& c) {
  const SampleTiming* t = SampleTimingOf(c);
  if (!t) return {};
  return {t->sample_period_s, t->delay_samples, t->derivative_filter_time_constant_s};
}

// The continuous C(s) G(s), or the sampled loop exactly in z (its difference equation, the hold
// and the delay line's z^-d on the plant's zero-order-hold discretization).
LoopCheck CheckOn(const TransferFunction& plant, const PidTransfer& c, const Timing& t) {
  LoopCheck check;
  check.loop = t.period_s > 0.0 ? SampledLoopTransfer({c.kp, c.ki, c.kd, c.tf_s}, plant, t.period_s,
                                                      t.delay_samples * t.period_s)
                                : LoopTransfer(c, plant);
  check.margins = ComputeMargins(check.loop);
  check.closed_loop_stable = Feedback(check.loop).IsStable();
  return check;
}

struct Problem {
  const TuningOptions* options = nullptr;
  bool force = false;
  bool integral = false;            // position: Ki searched
  ControllerOptions start;          // the written form
  std::vector<double> start_gains;  // position: kp, kd[, ki]; force: kp, ki
  std::vector<double> upper;        // log-factor upper bounds
  std::vector<LoopModel> models;
  Timing timing;
  // Position: the step and press-stroke runs; force: the press cycle.
  Scenario step_run, press_run;
  ForceWindow window{};
  double initial_step = 0.0, initial_press = 0.0;
  std::optional<MicrocontrollerLawOptions> firmware;
  PotentiometerOptions sensor;
  double half_stroke_m = 0.0;
  int evaluations = 0;
  double best = std::numeric_limits<double>::infinity();
  double best_feasible_objective = std::numeric_limits<double>::infinity();
  std::vector<double> best_feasible_x;  // empty until a point meets both floors

  std::vector<double> GainsAt(const std::vector<double>& x) const {
    std::vector<double> g(start_gains.size());
    for (std::size_t i = 0; i < g.size(); ++i) g[i] = start_gains[i] * std::exp(x[i]);
    return g;
  }

  // The start's form with these gains.
  ControllerOptions With(const std::vector<double>& g) const {
    ControllerOptions c = start;
    if (force) {
      auto& p = std::get<PressCycleOptions>(c);
      p.force_kp_v_per_n = g[0], p.force_ki_v_per_n_s = g[1];
    } else {
      SetPositionGains(c, g[0], integral ? g[2] : 0.0, g[1]);
    }
    return c;
  }

  // The controller as the margins see it: the firmware's stored gains when it runs.
  PidTransfer Transfer(const std::vector<double>& g) const {
    if (force) return {g[0], g[1], 0.0, 0.0};
    PidTransfer c{g[0], integral ? g[2] : 0.0, g[1], timing.filter_s};
    if (firmware) {
      MicrocontrollerLawOptions f = *firmware;
      f.law.kp_v_per_m = c.kp, f.law.ki_v_per_m_s = c.ki, f.law.kd_v_s_per_m = c.kd;
      const FirmwareGains stored = FirmwareGainsFor(f, sensor, half_stroke_m);
      c.kp = stored.report[0].quantized, c.ki = stored.report[1].quantized;
      c.kd = stored.report[2].quantized, c.tf_s = stored.report[3].quantized;
    }
    return c;
  }

  std::vector<LoopCheck> Checks(const std::vector<double>& g) const {
    const PidTransfer c = Transfer(g);
    std::vector<LoopCheck> out;
    for (const LoopModel& m : models) out.push_back(CheckOn(m.plant, c, timing));
    return out;
  }

  // Position: the step's and the press stroke's ITAE; force: the force ITAE (second 0).
  std::pair<double, double> Itaes(const std::vector<double>& g) {
    Scenario a = step_run, b = press_run;
    if (force) {
      a.controller = With(g);
      return {ForceItae(Simulate(a).signals, window), 0.0};
    }
    a.controller = b.controller = RunController(With(g));
    return {PositionItae(Simulate(a).signals), PositionItae(Simulate(b).signals)};
  }

  // What the objective's runs with gains g end in, each held 1 s longer at its end: a stop, or a
  // sustained oscillation wider than the settling band (2 % of the run's travel, where a step's
  // verdict turns "oscillating") or inside it (a limit cycle: friction's hunting). A step is
  // judged after its step, the press stroke after its last corner; a reference still moving at
  // the end (not a step) is not judged.
  std::vector<CheckFinding> FindingsWith(const std::vector<double>& g) const {
    std::vector<CheckFinding> found;
    for (const Scenario* run : {&step_run, &press_run}) {
      if (run == &step_run && !run->reference.is_step()) continue;
      Scenario s = *run;
      s.controller = RunController(With(g));
      s.duration_s += 1.0;
      // From the piston's start: a step at t = 0 has its final value only in the range.
      const ValueRange span = s.reference.Range(s.duration_s);
      const double start_m = s.initial_state.Find(signal_name::kPositionM).value_or(0.0);
      const double travel_m = std::max(span.high, start_m) - std::min(span.low, start_m);
      const CheckFinding::Run which =
          run == &step_run ? CheckFinding::Run::kStep : CheckFinding::Run::kPressStroke;
      SignalLog log;
      try {
        log = Simulate(s).signals;
      } catch (const SimulationError& e) {  // a run that cannot go on fails the check, said so
        found.push_back({which, CheckFinding::Kind::kStopped, 0.0, 0.0, e.what()});
        continue;
      }
      const auto o = FinalOscillation(log, s.reference.breakpoints_s().back(), 1e-3 * travel_m);
      if (!o) continue;
      const bool wide = o->amplitude_m > StepMetricOptions{}.settling_threshold * travel_m;
      found.push_back({which,
                       wide ? CheckFinding::Kind::kOscillating : CheckFinding::Kind::kLimitCycle,
                       o->amplitude_m,
                       o->frequency_hz,
                       {}});
    }
    return found;
  }

  double Objective(const std::vector<double>& g) {
    ++evaluations;
    double j;
    try {
      const auto [first, second] = Itaes(g);
      j = force ? first / initial_step : first / initial_step + second / initial_press;
    } catch (const std::exception&) {
      j = 1e9;  // a diverging run is as bad as can be
    }
    if (!std::isfinite(j)) j = 1e9;
    best = std::min(best, j);
    if (options->progress) options->progress({evaluations, options->max_evaluations, best});
    return j;
  }
};

// Each floor minus the smallest margin over the models (<= 0 when met): gain (dB), phase (deg).
std::pair<double, double> MarginShortfalls(const Problem& p, const std::vector<double>& x) {
  double gain = -std::numeric_limits<double>::infinity(), phase = gain;
  for (const LoopCheck& c : p.Checks(p.GainsAt(x))) {
    // An unstable closed loop violates both, by more than any margin of -1 would.
    const double gm = c.closed_loop_stable ? c.margins.gain_margin_db() : -1.0;
    const double pm = c.closed_loop_stable ? c.margins.phase_margin_deg() : -1.0;
    gain = std::max(gain, p.options->min_gain_margin_db - std::min(gm, 100.0));
    phase = std::max(phase, p.options->min_phase_margin_deg - std::min(pm, 180.0));
  }
  return {gain, phase};
}

bool MeetsTheFloors(const Problem& p, const std::vector<double>& x) {
  const auto [gain, phase] = MarginShortfalls(p, x);
  return gain <= kMarginToleranceDbOrDeg && phase <= kMarginToleranceDbOrDeg;
}

// COBYLA's last point may lie just outside a floor when the evaluation limit stops it: the best
// point that met them is kept beside it.
double ObjectiveThunk(const std::vector<double>& x, std::vector<double>&, void* data) {
  auto* p = static_cast<Problem*>(data);
  const double j = p->Objective(p->GainsAt(x));
  if (j < p->best_feasible_objective && MeetsTheFloors(*p, x)) {
    p->best_feasible_objective = j;
    p->best_feasible_x = x;
  }
  return j;
}

template <bool phase>
double MarginConstraint(const std::vector<double>& x, std::vector<double>&, void* data) {
  const auto [gain, phase_deg] = MarginShortfalls(*static_cast<const Problem*>(data), x);
  return phase ? phase_deg : gain;
}

// The largest log factor over `start` that the firmware's format holds for gain `index` (Kp 0,
// Kd 1, Ki 2), at most kLogRange: bisection on the format's refusal.
double FirmwareUpper(const Problem& p, std::size_t index) {
  const auto fits = [&](double log_factor) {
    std::vector<double> g = p.start_gains;
    g[index] *= std::exp(log_factor);
    try {
      p.Transfer(g);
      return true;
    } catch (const FirmwareGainError&) {
      return false;
    }
  };
  if (fits(kLogRange)) return kLogRange;
  double lo = 0.0, hi = kLogRange;
  for (int i = 0; i < 60; ++i) (fits(0.5 * (lo + hi)) ? lo : hi) = 0.5 * (lo + hi);
  return lo;
}

// The positions the position loop is checked at: where its step starts and ends, and five across
// the travel both runs span (the press stroke's too): a two-chamber press's oil column is softest
// at mid-stroke, which a model at the step's ends alone misses.
std::vector<double> OperatingPositions(const Scenario& step_run, const Scenario& press_run) {
  const double start_m = step_run.initial_state.Find(signal_name::kPositionM).value_or(0.0);
  std::vector<double> positions{start_m};
  if (const auto* s = std::get_if<StepShape>(&step_run.reference.shape()); s && s->final != start_m)
    positions.push_back(s->final);
  const ValueRange a = step_run.reference.Range(step_run.duration_s),
                   b = press_run.reference.Range(press_run.duration_s);
  const double lo = std::min({a.low, b.low, start_m}), hi = std::max({a.high, b.high, start_m});
  for (int k = 0; k < 5; ++k) {
    const double x = lo + (hi - lo) * k / 4.0;
    if (std::none_of(positions.begin(), positions.end(),
                     [&](double p) { return std::abs(p - x) <= 1e-9 * (hi - lo); }))
      positions.push_back(x);
  }
  return positions;
}

void SetUpPosition(Problem& p, const Scenario& base, const TuningOptions& o) {
  const std::string family = PositionFamily(base, o.controller);
  p.integral = family == "pid";
  p.start = PositionStart(base, family);
  const Scenario free = PositionLoopBase(base);
  p.step_run = free;
  if (std::holds_alternative<PressCycleOptions>(base.controller)) {
    p.step_run.reference = Reference::Step(ComparisonStep(base));
    p.step_run.duration_s = 1.0;
  }
  p.press_run = PressStrokeRun(free);
  p.models = PositionLoopModels(free, OperatingPositions(p.step_run, p.press_run));
  p.timing = TimingOf(p.start);
  const PositionGains start = PositionGainsOf(RunController(p.start)).value_or(PositionGains{});
  const double kp = start.kp_v_per_m, ki = start.ki_v_per_m_s, kd = start.kd_v_s_per_m;
  if (!(kp > 0.0 && kd > 0.0 && (!p.integral || ki > 0.0)))
    throw std::invalid_argument(fmt::format(
        "tune: the starting gains must be > 0 to be scaled (Kp {:g} V/m, Kd {:g} V s/m{}); set "
        "them in [controller]{}",
        kp, kd, p.integral ? fmt::format(", Ki {:g} V/(m s)", ki) : "",
        p.integral && ki == 0.0 && kp > 0.0 && kd > 0.0
            ? " (a PID started with Ki = 0 is a PD: --controller pd tunes Kp and Kd alone; or "
              "give ki_v_per_m_s a start: Kp times a tenth of the crossover in rad/s is usual)"
            : ""));
  p.start_gains = {kp, kd};
  if (p.integral) p.start_gains.push_back(ki);
}

void SetUpForce(Problem& p, const Scenario& base, const TuningOptions& o) {
  if (!o.controller.empty())
    throw std::invalid_argument(
        "--loop force tunes the press cycle's force PI (force_kp_v_per_n, force_ki_v_per_n_s); "
        "--controller chooses the position loop's family");
  const auto* cycle = std::get_if<PressCycleOptions>(&base.controller);
  if (!cycle)
    throw std::invalid_argument(fmt::format(
        "--loop force tunes a press cycle's force PI: [controller] kind = \"press_cycle\", not "
        "\"{}\"",
        ControllerKind(base.controller)));
  p.force = true;
  p.models = ForceLoopModels(base);
  PressCycleOptions start = *cycle;
  if (start.force_ki_v_per_n_s == 0.0)
    start.force_ki_v_per_n_s = kForceIntegralPerS * start.force_kp_v_per_n;
  p.start = start;
  p.start_gains = {start.force_kp_v_per_n, start.force_ki_v_per_n_s};
  p.timing = {start.sample_period_s, start.delay_samples, 0.0};
  p.window = {start.press_force_n, start.contact_force_n, start.press_position_m, 0.0};
  // The window from the start's run: contact to the end of its dwell (its first sample in the
  // band plus dwell_s), or to the run's end when it never reaches the band.
  const SignalLog log = Simulate([&] {
                          Scenario s = base;
                          s.controller = start;
                          return s;
                        }())
                            .signals;
  const std::optional<double> contact = ContactTime(log, p.window);
  if (!contact)
    throw std::invalid_argument(fmt::format(
        "--loop force: the starting press never touches the workpiece within the run's {:g} s "
        "(the piston force stays below contact_force_n = {:g} N)",
        base.duration_s, start.contact_force_n));
  const auto t = log.Column(signal_name::kTimeS), f = log.Column(signal_name::kPistonForceN);
  double end_s = t.back();
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] >= *contact && std::abs(f[i] - start.press_force_n) <= start.dwell_band_n) {
      end_s = std::min(t.back(), t[i] + start.dwell_s);
      break;
    }
  p.window.window_s = end_s - *contact;
  p.step_run = base;
  // The return is not in the objective: the runs stop a little after the window.
  p.step_run.duration_s = std::min(base.duration_s, end_s + 0.05);
}

SearchStatus SearchStatusOf(nlopt::result result) {
  switch (result) {
    case nlopt::XTOL_REACHED:
      return SearchStatus::kConvergedStep;
    case nlopt::SUCCESS:
    case nlopt::FTOL_REACHED:
    case nlopt::STOPVAL_REACHED:
      return SearchStatus::kConvergedObjective;
    case nlopt::MAXEVAL_REACHED:
    case nlopt::MAXTIME_REACHED:
      return SearchStatus::kEvaluationLimit;
    default:  // the failures NLopt's C++ interface throws instead
      return SearchStatus::kFailed;
  }
}

}  // namespace

std::string ToString(TuningLoop loop) { return loop == TuningLoop::kForce ? "force" : "position"; }

TuningLoop ParseTuningLoop(const std::string& name) {
  if (name == "position") return TuningLoop::kPosition;
  if (name == "force") return TuningLoop::kForce;
  throw std::invalid_argument(fmt::format("--loop {}: allowed: position, force", name));
}

std::string ToString(TunedLaw law) {
  switch (law) {
    case TunedLaw::kPd:
      return "pd";
    case TunedLaw::kPid:
      return "pid";
    case TunedLaw::kPi:
      return "pi";
  }
  return "pd";
}

std::string ToString(SearchStatus status) {
  switch (status) {
    case SearchStatus::kConvergedStep:
      return "converged_step";
    case SearchStatus::kConvergedObjective:
      return "converged_objective";
    case SearchStatus::kEvaluationLimit:
      return "evaluation_limit";
    case SearchStatus::kRoundoffLimited:
      return "roundoff_limited";
    case SearchStatus::kFailed:
      return "failed";
  }
  return "failed";
}

LeastDampedPole LeastDampedPoleOf(const TransferFunction& loop) {
  LeastDampedPole worst;
  for (Complex pole : Feedback(loop).Poles()) {
    if (std::abs(pole) == 0.0) continue;
    // z = e^{sT}: a real negative z rings at the Nyquist frequency (s = (ln|z| + j pi) / T).
    if (loop.is_discrete()) pole = std::log(pole) / loop.sample_time_s();
    if (pole.imag() == 0.0) continue;
    const double z = -pole.real() / std::abs(pole);
    if (z < worst.damping_ratio) worst.damping_ratio = z, worst.natural_rad_s = std::abs(pole);
  }
  // A resonance only when lightly damped (either side of the axis): a well-damped pole has no
  // peak of its own, and a window about it reads the crossover's or a type-1 loop's gain instead.
  if (!std::isfinite(worst.natural_rad_s) || !(std::abs(worst.damping_ratio) < kLightDampingRatio))
    return worst;
  // Its peak is about 2 zeta wide: 161 points over two widths each side, a fortieth of one apart.
  const double width = 4.0 * std::max(std::abs(worst.damping_ratio), 1e-4);
  const std::vector<double> w =
      LogSpace(worst.natural_rad_s * (1.0 - width), worst.natural_rad_s * (1.0 + width), 161);
  worst.loop_peak_db = -std::numeric_limits<double>::infinity();
  for (const BodePoint& b : Bode(loop, w))
    worst.loop_peak_db = std::max(worst.loop_peak_db, b.magnitude_db);
  return worst;
}

namespace {

bool Fails(const std::vector<CheckFinding>& findings) {
  return std::any_of(findings.begin(), findings.end(), [](const CheckFinding& f) {
    return f.kind != CheckFinding::Kind::kLimitCycle;
  });
}

bool HasLimitCycle(const std::vector<CheckFinding>& findings) {
  return std::any_of(findings.begin(), findings.end(), [](const CheckFinding& f) {
    return f.kind == CheckFinding::Kind::kLimitCycle;
  });
}

// The widest oscillation among the findings that fail the check (0 when only stops).
double WidestFailingM(const std::vector<CheckFinding>& findings) {
  double widest_m = 0.0;
  for (const CheckFinding& f : findings)
    if (f.kind == CheckFinding::Kind::kOscillating) widest_m = std::max(widest_m, f.amplitude_m);
  return widest_m;
}

// The simulation check of the position loop's gains g (TuningResult::simulation_check).
SimulationCheck CheckBySimulation(const Problem& p, const std::vector<double>& g,
                                  double min_gain_margin_db) {
  SimulationCheck check;
  check.ran = true;
  check.step_run = p.step_run.reference.is_step();
  check.min_gain_margin_db = min_gain_margin_db;
  check.raise_factor = std::pow(10.0, min_gain_margin_db / 40.0);
  std::vector<double> raised = g;
  for (double& gain : raised) gain *= check.raise_factor;
  try {
    p.Transfer(raised);
  } catch (const FirmwareGainError&) {
    check.raised_fits = false;  // the firmware cannot store them: only the tuned gains run
  }
  // An oscillation within two steps of the position ADC is its quantization's limit cycle.
  check.adc_bits = p.sensor.adc_bits;
  check.stroke_m = 2.0 * p.half_stroke_m;
  check.adc_step_m =
      p.sensor.adc_bits > 0 ? check.stroke_m / std::ldexp(1.0, p.sensor.adc_bits) : 0.0;
  check.tuned = p.FindingsWith(g);
  if (Fails(check.tuned)) {
    check.verdict = CheckVerdict::kTunedGainsFail;
  } else if (check.raised_fits) {
    check.raised = p.FindingsWith(raised);
    if (Fails(check.raised)) check.verdict = CheckVerdict::kRaisedGainsFail;
  }
  if (check.passed())
    check.verdict = HasLimitCycle(check.tuned) || HasLimitCycle(check.raised)
                        ? CheckVerdict::kLimitCycle
                        : CheckVerdict::kNoOscillation;
  else {
    // A run that only stopped has no oscillation to call a limit cycle.
    const double widest_m =
        WidestFailingM(check.verdict == CheckVerdict::kTunedGainsFail ? check.tuned : check.raised);
    check.quantization_limit_cycle = widest_m > 0.0 && widest_m <= 2.0 * check.adc_step_m;
  }
  return check;
}

// Each constraint the tuned loop fails, with its value and floor; empty when all hold.
std::string Infeasibility(const TuningResult& r, const TuningOptions& o) {
  if (!r.closed_loop_stable) return "the linearized closed loop is unstable";
  std::string out;
  if (r.gain_margin_db < o.min_gain_margin_db - kMarginToleranceDbOrDeg)
    out = fmt::format("gain margin {:.3f} dB is below the floor {:g} dB", r.gain_margin_db,
                      o.min_gain_margin_db);
  if (r.phase_margin_deg < o.min_phase_margin_deg - kMarginToleranceDbOrDeg)
    out += fmt::format("{}phase margin {:.3f} deg is below the floor {:g} deg",
                       out.empty() ? "" : "; ", r.phase_margin_deg, o.min_phase_margin_deg);
  return out;
}

}  // namespace

void TuningOptions::Validate() const {
  if (!controller.empty() && controller != "pd" && controller != "pid")
    throw std::invalid_argument(fmt::format("--controller {}: tuning takes pd or pid", controller));
  if (!(min_gain_margin_db >= 0.0))
    throw std::invalid_argument("--min-gain-margin-db must be >= 0");
  if (!(min_phase_margin_deg >= 0.0 && min_phase_margin_deg < 90.0))
    throw std::invalid_argument("--min-phase-margin-deg must be in [0, 90)");
  if (max_evaluations < 10)
    throw std::invalid_argument(
        "--max-evaluations must be >= 10: the starting design and a first simplex around it "
        "(one run per gain) come before the search moves");
}

LoopCheck CheckLoop(const Scenario& base, double kp, double ki, double kd) {
  base.RequirePaperPlant("CheckLoop");
  const Timing t = TimingOf(base.controller);
  return CheckOn(PositionLoopModels(base, {}).at(0).plant, {kp, ki, kd, t.filter_s}, t);
}

TuningResult Tune(const Scenario& base, const TuningOptions& o) {
  o.Validate();
  Problem p;
  p.options = &o;
  TuningResult r{};
  if (o.loop == TuningLoop::kForce) {
    SetUpForce(p, base, o);
  } else {
    SetUpPosition(p, base, o);
    bool removed = false;
    PositionLoopBase(base, &removed);
    if (removed)
      r.notes.push_back(
          "the position runs leave the workpiece out: the press cycle leaves position control at "
          "contact; its step is 39 mm from its initial position");
  }
  p.firmware = FirmwareLawOf(p.start);
  p.sensor = base.sensor;
  p.half_stroke_m = RangesOf(base.plant).half_stroke_m;
  if (const auto* l = std::get_if<MicrocontrollerLawOptions>(&p.start);
      l && l->firmware && !std::holds_alternative<MicrocontrollerLawOptions>(base.controller))
    r.notes.push_back(
        "firmware = true: the firmware's PID has no velocity feedforward, so the tuned PID has "
        "none (velocity_feedforward_v_s_per_m = 0)");
  const std::size_t n = p.start_gains.size();
  p.upper.assign(n, kLogRange);
  if (p.firmware) {
    for (std::size_t i = 0; i < n; ++i) p.upper[i] = FirmwareUpper(p, i);
    r.notes.push_back(
        "firmware = true: each gain is searched within what the firmware's Q formats hold, and "
        "the margins are read with the gains as the firmware stores them");
  }
  // The start's runs set the scale: a start that cannot run is refused, not tuned.
  try {
    const auto [first, second] = p.Itaes(p.start_gains);
    p.initial_step = first;
    p.initial_press = second;
  } catch (const std::exception& e) {
    throw std::invalid_argument(fmt::format("tune: the starting design's run fails: {}", e.what()));
  }
  if (!(p.initial_step > 0.0 && std::isfinite(p.initial_step)) ||
      (!p.force && !(p.initial_press > 0.0 && std::isfinite(p.initial_press))))
    throw std::invalid_argument(
        "tune: the starting design's ITAE is zero or not finite: nothing to scale the objective "
        "by");
  p.evaluations = 1;
  nlopt::opt opt(nlopt::LN_COBYLA, static_cast<unsigned>(n));
  opt.set_lower_bounds(std::vector<double>(n, -kLogRange));
  opt.set_upper_bounds(p.upper);
  opt.set_min_objective(ObjectiveThunk, &p);
  opt.add_inequality_constraint(MarginConstraint<false>, &p, kMarginToleranceDbOrDeg);
  opt.add_inequality_constraint(MarginConstraint<true>, &p, kMarginToleranceDbOrDeg);
  opt.set_maxeval(o.max_evaluations - 1);  // the starting design's run is the first
  opt.set_xtol_rel(1e-3);
  opt.set_initial_step(0.5);
  std::vector<double> x(n, 0.0);
  const double start_objective = p.force ? 1.0 : 2.0;
  double best = start_objective;
  if (MeetsTheFloors(p, x)) p.best_feasible_objective = start_objective, p.best_feasible_x = x;
  try {
    r.search_status = SearchStatusOf(opt.optimize(x, best));
  } catch (const nlopt::roundoff_limited& e) {
    r.search_status = SearchStatus::kRoundoffLimited;
    r.search_error = e.what();
  } catch (const std::exception& e) {
    r.search_status = SearchStatus::kFailed;
    r.search_error = e.what();
  }
  if (!p.best_feasible_x.empty() && (!MeetsTheFloors(p, x) || p.best_feasible_objective < best)) {
    x = p.best_feasible_x;
    best = p.best_feasible_objective;
    r.kept_best_within_floors = true;
  }
  const std::vector<double> g = p.GainsAt(x);
  r.loop = p.force ? TuningLoop::kForce : TuningLoop::kPosition;
  r.tuned = base;
  r.tuned.controller = p.With(g);
  r.kind = ControllerKind(r.tuned.controller);
  r.objective = best;
  r.initial_objective = start_objective;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (p.force) {
    r.controller = TunedLaw::kPi;
    r.kp_v_per_m = r.ki_v_per_m_s = r.kd_v_s_per_m = nan;
    r.initial_kp = r.initial_ki = r.initial_kd = nan;
    r.velocity_feedforward_v_s_per_m = nan;
    r.gains = {{"force_kp_v_per_n", "V/N", p.start_gains[0], g[0], true},
               {"force_ki_v_per_n_s", "V/(N s)", p.start_gains[1], g[1], true}};
  } else {
    r.controller = p.integral ? TunedLaw::kPid : TunedLaw::kPd;
    r.kp_v_per_m = g[0];
    r.kd_v_s_per_m = g[1];
    r.ki_v_per_m_s = p.integral ? g[2] : 0.0;
    r.initial_kp = p.start_gains[0];
    r.initial_kd = p.start_gains[1];
    r.initial_ki = p.integral ? p.start_gains[2] : 0.0;
    // The PDs have none; the press cycle runs as its PID.
    r.velocity_feedforward_v_s_per_m = PositionGainsOf(RunController(r.tuned.controller))
                                           .value_or(PositionGains{})
                                           .velocity_feedforward_v_s_per_m;
    r.gains.push_back({"kp_v_per_m", "V/m", r.initial_kp, r.kp_v_per_m, true});
    if (p.integral)
      r.gains.push_back({"ki_v_per_m_s", "V/(m s)", r.initial_ki, r.ki_v_per_m_s, true});
    if (!p.integral && std::holds_alternative<PressCycleOptions>(r.tuned.controller))
      r.gains.push_back({"ki_v_per_m_s", "V/(m s)", 0.0, 0.0, false});
    r.gains.push_back({"kd_v_s_per_m", "V s/m", r.initial_kd, r.kd_v_s_per_m, true});
    if (p.integral && !std::holds_alternative<PressCycleOptions>(r.tuned.controller))
      r.gains.push_back({"velocity_feedforward_v_s_per_m", "V s/m",
                         r.velocity_feedforward_v_s_per_m, r.velocity_feedforward_v_s_per_m,
                         false});
  }
  const std::vector<LoopCheck> checks = p.Checks(g);
  r.closed_loop_stable = true;
  r.gain_margin_db = r.phase_margin_deg = r.delay_margin_s =
      std::numeric_limits<double>::infinity();
  r.phase_crossover_rad_s = r.gain_crossover_rad_s = nan;
  r.sample_period_s = p.timing.period_s;
  for (std::size_t i = 0; i < checks.size(); ++i) {
    const Margins& m = checks[i].margins;
    const LeastDampedPole pole = LeastDampedPoleOf(checks[i].loop);
    r.models.push_back({p.models[i].label, m.gain_margin_db(), m.phase_crossover_rad_s(),
                        m.phase_margin_deg(), m.gain_crossover_rad_s(), m.delay_margin_s(),
                        checks[i].closed_loop_stable, pole.damping_ratio, pole.natural_rad_s,
                        pole.loop_peak_db});
    r.closed_loop_stable = r.closed_loop_stable && checks[i].closed_loop_stable;
    if (!(m.gain_margin_db() >= r.gain_margin_db)) {
      r.gain_margin_db = m.gain_margin_db();
      r.phase_crossover_rad_s = m.phase_crossover_rad_s();
    }
    r.delay_margin_s = std::min(r.delay_margin_s, m.delay_margin_s());
    if (!(m.phase_margin_deg() >= r.phase_margin_deg)) {
      r.phase_margin_deg = m.phase_margin_deg();
      r.gain_crossover_rad_s = m.gain_crossover_rad_s();
    }
  }
  r.infeasibility = Infeasibility(r, o);
  const bool margins_met = r.infeasibility.empty();
  if (margins_met && !p.force) r.simulation_check = CheckBySimulation(p, g, o.min_gain_margin_db);
  r.feasible = margins_met && r.simulation_check.passed();
  r.evaluations = p.evaluations;
  r.max_evaluations = o.max_evaluations;
  return r;
}

}  // namespace hydroservo
