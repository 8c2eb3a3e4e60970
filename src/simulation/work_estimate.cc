#include "simulation/work_estimate.h"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "model/plant.h"
#include "simulation/scenario.h"

namespace hydroservo {
namespace {

// A byte count as people read it: "10.2 GB".
std::string Bytes(double bytes) {
  if (bytes >= 1e9) return fmt::format("{:.3g} GB", bytes * 1e-9);
  if (bytes >= 1e6) return fmt::format("{:.3g} MB", bytes * 1e-6);
  return fmt::format("{:.3g} kB", bytes * 1e-3);
}

}  // namespace

WorkEstimate EstimateWork(const Scenario& s, std::size_t columns) {
  WorkEstimate w;
  if (const SampleTiming* timing = SampleTimingOf(s.controller))
    // Samples at k T for k T < duration_s; a ratio a rounding off a whole number counts as it.
    w.controller_samples = std::ceil(s.duration_s / timing->sample_period_s - 1e-9);
  if (s.solver.method == SolverMethod::kRk4)
    w.steps_lower_bound = std::ceil(s.duration_s / s.solver.fixed_step_s - 1e-9);
  w.output_rows = std::floor(s.duration_s / s.output_step_s + 1e-9) + 1.0;
  w.output_bytes = w.output_rows * static_cast<double>(columns) * kEstimatedCsvBytesPerField;
  return w;
}

std::size_t SignalColumnCount(const Plant& plant) {
  return 3 + plant.states().size() + plant.outputs().size();
}

void RequireBoundedWork(const Scenario& s, const Plant& plant) {
  const std::size_t columns = SignalColumnCount(plant);
  const WorkEstimate w = EstimateWork(s, columns);
  // NaN compares false: a count is refused unless it is known to be within the cap.
  if (!(w.controller_samples <= s.max_samples))
    throw std::invalid_argument(fmt::format(
        "the run would take {:.3g} controller samples (duration_s = {:g} s at controller "
        "sample_period_s = {:g} s), more than [simulation] max_samples = {:g}: lengthen "
        "sample_period_s, shorten duration_s, or raise max_samples if the run is meant to be "
        "that long",
        w.controller_samples, s.duration_s, SampleTimingOf(s.controller)->sample_period_s,
        s.max_samples));
  if (!(w.steps_lower_bound <= s.max_samples))
    throw std::invalid_argument(fmt::format(
        "rk4 would take at least {:.3g} steps (duration_s = {:g} s at [solver] fixed_step_s = "
        "{:g} s), more than [simulation] max_samples = {:g}: lengthen fixed_step_s, shorten "
        "duration_s, or raise max_samples if the run is meant to be that long",
        w.steps_lower_bound, s.duration_s, s.solver.fixed_step_s, s.max_samples));
  if (!(w.output_bytes <= s.max_output_bytes))
    throw std::invalid_argument(fmt::format(
        "the run would write {:.3g} rows of {} signals (duration_s = {:g} s at output_step_s = "
        "{:g} s), about {} of signals.csv, more than [simulation] max_output_bytes = {:g} ({}): "
        "lengthen output_step_s, shorten duration_s, or raise max_output_bytes",
        w.output_rows, columns, s.duration_s, s.output_step_s, Bytes(w.output_bytes),
        s.max_output_bytes, Bytes(s.max_output_bytes)));
}

}  // namespace hydroservo
