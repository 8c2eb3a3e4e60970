#include "study/compare.h"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace hydroservo {
namespace {

MicrocontrollerPdOptions Timing(const Scenario& base) {
  if (const auto* m = std::get_if<MicrocontrollerPdOptions>(&base.controller)) return *m;
  if (const auto* l = std::get_if<MicrocontrollerLawOptions>(&base.controller)) {
    MicrocontrollerPdOptions t;
    t.sample_period_s = l->sample_period_s;
    t.delay_samples = l->delay_samples;
    t.dac_bits = l->dac_bits;
    t.derivative_filter_time_constant_s = l->derivative_filter_time_constant_s;
    return t;
  }
  return {};
}

}  // namespace

ControllerOptions ControllerFor(const std::string& name, const Scenario& base) {
  const MicrocontrollerPdOptions timing = Timing(base);
  if (name == "pd") {
    MicrocontrollerPdOptions pd;  // the paper's gains in the base's microcontroller
    pd.sample_period_s = timing.sample_period_s;
    pd.delay_samples = timing.delay_samples;
    pd.dac_bits = timing.dac_bits;
    pd.derivative_filter_time_constant_s = timing.derivative_filter_time_constant_s;
    return pd;
  }
  LawKind kind;
  if (name == "pid") {
    kind = LawKind::kPid;
  } else if (name == "statefb") {
    kind = LawKind::kStateFeedback;
  } else if (name == "smc") {
    kind = LawKind::kSlidingMode;
  } else if (name == "fl") {
    kind = LawKind::kFeedbackLinearization;
  } else {
    throw std::invalid_argument(
        fmt::format("--controllers: \"{}\" is unknown; allowed: pd, pid, statefb, smc, fl", name));
  }
  MicrocontrollerLawOptions o;
  o.law = DesignLaw(kind, base.RequirePaperPlant("compare"));
  o.sample_period_s = timing.sample_period_s;
  o.delay_samples = timing.delay_samples;
  o.dac_bits = timing.dac_bits;
  o.derivative_filter_time_constant_s = timing.derivative_filter_time_constant_s;
  return o;
}

std::vector<ComparisonRow> CompareControllers(const Scenario& base,
                                              const std::vector<std::string>& names) {
  Scenario step = base;
  if (!base.reference.is_step()) {
    const double start_m = base.initial_state.Find("position_m").value_or(0.0);
    step.reference = Reference::Step({start_m, start_m + 0.039, 0.0});
    step.duration_s = 1.0;
  }
  Scenario press = base;
  const PressStrokeShape shape;
  press.reference = Reference::PressStroke(shape);
  press.initial_state = {};
  press.initial_state.Set("position_m", shape.start);
  press.duration_s = press.reference.breakpoints_s().back() + 0.5;
  std::vector<ComparisonRow> rows;
  for (const std::string& name : names) {
    ComparisonRow row;
    row.controller = name;
    step.controller = press.controller = ControllerFor(name, base);
    row.step_signals = Simulate(step).signals;
    row.press_signals = Simulate(press).signals;
    row.step = ComputeMetrics(row.step_signals, step.reference, true);
    row.press = ComputeMetrics(row.press_signals, press.reference, true);
    double sum_sq = 0.0;
    for (double u : row.press_signals.Column("command_v")) sum_sq += u * u;
    row.control_effort_v = std::sqrt(sum_sq / static_cast<double>(row.press_signals.size()));
    rows.push_back(std::move(row));
  }
  return rows;
}

}  // namespace hydroservo
