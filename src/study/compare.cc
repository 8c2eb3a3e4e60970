#include "study/compare.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "io/metrics_json.h"
#include "model/plant_kinds.h"
#include "model/signal_names.h"
#include "simulation/controller_descriptors.h"
#include "study/loop_models.h"

namespace hydroservo {
namespace {

// The base's microcontroller timing, the paper's for a continuous or open-loop base.
SampleTiming Timing(const Scenario& base) {
  const SampleTiming* t = SampleTimingOf(base.controller);
  return t ? *t : SampleTiming{};
}

double HalfStroke(const Scenario& base) { return RangesOf(base.plant).half_stroke_m; }

// The law a compare name stands for: pid, statefb, smc, fl; nullopt for another (pd is no law).
std::optional<LawKind> LawKindNamed(const std::string& name) {
  if (name == "pid") return LawKind::kPid;
  if (name == "statefb") return LawKind::kStateFeedback;
  if (name == "smc") return LawKind::kSlidingMode;
  if (name == "fl") return LawKind::kFeedbackLinearization;
  return std::nullopt;
}

}  // namespace

DirectionalVelocityGains TwoChamberVelocityGains(const Scenario& base) {
  if (base.paper_plant())
    throw std::invalid_argument(
        "the directional velocity gains are the two-chamber plant's; the paper's plant has one "
        "K_v (model/linearize.h)");
  const double x_m = base.initial_state.Find(signal_name::kPositionM).value_or(0.0);
  const std::vector<LoopModel> models = PositionLoopModels(base, {x_m});
  return {VelocityGain(models.at(0).plant), VelocityGain(models.at(1).plant)};
}

ControllerOptions ControllerFor(const std::string& name, const Scenario& base) {
  const SampleTiming timing = Timing(base);
  if (name == "pd") {
    MicrocontrollerPdOptions pd;  // the paper's gains in the base's microcontroller
    pd.timing() = timing;
    return pd;
  }
  const std::optional<LawKind> named = LawKindNamed(name);
  if (!named)
    throw std::invalid_argument(
        fmt::format("--controllers: \"{}\" is unknown; allowed: pd, pid, statefb, smc, fl", name));
  const LawKind kind = *named;
  MicrocontrollerLawOptions o;
  if (const PlantParameters* paper = base.paper_plant()) {
    o.law = DesignLaw(kind, *paper);
  } else {
    if (kind == LawKind::kStateFeedback)
      throw std::invalid_argument(
          "--controllers statefb: the state feedback's design places the poles of the paper's "
          "position-velocity-load-pressure model; on the two-chamber plant P1 - P2 is not the "
          "piston force (A1 P1 - A2 P2) and no such design exists here: allowed on this plant: "
          "pd, pid, smc");
    if (kind == LawKind::kFeedbackLinearization)
      throw std::invalid_argument(
          "--controllers fl: the feedback linearization inverts the paper's symmetric orifice "
          "equation (eq. 4) and runs on that plant alone: allowed on this plant: pd, pid, smc");
    const DirectionalVelocityGains k = TwoChamberVelocityGains(base);
    o.law.kind = kind;
    o.law.velocity_feedforward_v_s_per_m = k.feedforward_v_s_per_m();
    o.law.velocity_gain_m_s_per_v = 1.0 / k.feedforward_v_s_per_m();
  }
  o.timing() = timing;
  return o;
}

std::vector<std::string> DefaultComparedControllers(const Scenario& base) {
  if (base.paper_plant()) return {"pd", "pid", "statefb", "smc", "fl"};
  return {"pd", "pid", "smc"};
}

Scenario PositionLoopBase(const Scenario& base, bool* removed) {
  Scenario s = base;
  bool cut = false;
  if (auto* two = std::get_if<TwoChamberOptions>(&s.plant);
      two && std::holds_alternative<PressCycleOptions>(s.controller) &&
      two->external_force.workpiece() != nullptr) {
    std::erase_if(two->external_force.terms,
                  [](const ExternalForce& f) { return f.kind == ExternalForceKind::kWorkpiece; });
    if (two->external_force.terms.empty()) two->external_force = ExternalForces{};
    cut = true;
  }
  if (removed) *removed = cut;
  return s;
}

PressStrokeShape PressStrokeFor(const Scenario& base, bool* scaled) {
  PressStrokeShape shape;
  const double reach_m =
      std::max(std::abs(shape.start),
               std::abs(shape.start + shape.approach_distance + shape.press_distance));
  const double room_m = 0.8 * HalfStroke(base);
  const double f = reach_m > room_m ? room_m / reach_m : 1.0;
  if (scaled) *scaled = f < 1.0;
  for (double* v :
       {&shape.start, &shape.approach_distance, &shape.approach_speed_per_s, &shape.press_distance,
        &shape.press_speed_per_s, &shape.return_speed_per_s, &shape.acceleration_per_s2})
    *v *= f;
  return shape;
}

StepShape ComparisonStep(const Scenario& base) {
  const double start_m = base.initial_state.Find(signal_name::kPositionM).value_or(0.0);
  // Toward the farther end: a piston that starts at the outer end steps inward.
  const double direction = start_m > 0.0 ? -1.0 : 1.0;
  const double step_m = std::min(0.039, 0.5 * (HalfStroke(base) + std::abs(start_m)));
  return {start_m, start_m + direction * step_m, 0.0};
}

std::string DescribeStep(const StepShape& s, double start_m) {
  if (s.initial == start_m)
    return fmt::format("a {:g} mm step from {:g} mm", (s.final - s.initial) * 1e3, s.initial * 1e3);
  return fmt::format(
      "a step to {:g} mm from {:g} mm (the piston's initial position; the "
      "reference's initial_m is {:g} mm)",
      s.final * 1e3, start_m * 1e3, s.initial * 1e3);
}

std::optional<ControllerOptions> FileController(const std::string& name, const Scenario& base) {
  const std::optional<ComparedController> own = ComparedOf(base.controller);
  if (!own) return std::nullopt;
  const bool same = own->law ? LawKindNamed(name) == own->law : name == "pd";
  return same ? std::optional(own->run) : std::nullopt;
}

Scenario PressStrokeRun(const Scenario& base) {
  Scenario press = base;
  const PressStrokeShape shape = PressStrokeFor(base);
  press.reference = Reference::PressStroke(shape);
  press.initial_state = {};
  press.initial_state.Set(signal_name::kPositionM, shape.start);
  // The two-chamber plant starts from the base's chamber pressures (a balanced piston), not
  // from both chambers at tank pressure.
  for (const char* name : {signal_name::kCapPressurePa, signal_name::kRodPressurePa})
    if (const auto p = base.initial_state.Find(name)) press.initial_state.Set(name, *p);
  press.duration_s = press.reference.breakpoints_s().back() + 0.5;
  return press;
}

std::vector<ComparisonRow> CompareControllers(const Scenario& base,
                                              const std::vector<std::string>& names) {
  const Scenario free = PositionLoopBase(base);
  Scenario step = free;
  if (!base.reference.is_step()) {
    step.reference = Reference::Step(ComparisonStep(base));
    step.duration_s = 1.0;
  }
  Scenario press = PressStrokeRun(free);
  std::vector<ComparisonRow> rows;
  for (const std::string& name : names) {
    ComparisonRow row;
    row.controller = name;
    const std::optional<ControllerOptions> own = FileController(name, base);
    row.origin = own ? "file" : name == "pd" ? "paper" : "designed";
    step.controller = press.controller = own ? *own : ControllerFor(name, base);
    row.gains = ControllerGains(step.controller);
    row.step_signals = Simulate(step).signals;
    row.press_signals = Simulate(press).signals;
    row.step = ComputeMetrics(row.step_signals, step.reference, true);
    row.step_verdict = StepVerdict(row.step, true);
    row.press = ComputeMetrics(row.press_signals, press.reference, true);
    double sum_sq = 0.0;
    for (double u : row.press_signals.Column(signal_name::kCommandV)) sum_sq += u * u;
    row.control_effort_v = std::sqrt(sum_sq / static_cast<double>(row.press_signals.size()));
    rows.push_back(std::move(row));
  }
  return rows;
}

}  // namespace hydroservo
