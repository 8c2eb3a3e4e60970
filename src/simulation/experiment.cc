#include "simulation/experiment.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>

#include "model/plant_kinds.h"
#include "simulation/excitation.h"

namespace hydroservo {
namespace {

// The scenario driven by `excitation` (V): open loop, or through u = excitation - Kp x.
Scenario Driven(const Scenario& base, const Reference& excitation, const ExperimentOptions& o,
                double duration_s) {
  Scenario s = base;
  s.duration_s = duration_s;
  if (o.hold_kp_v_per_m > 0.0) {
    // r = excitation / Kp makes the PD's Kp (r - x) the excitation less the hold.
    s.controller = ContinuousPdOptions{o.hold_kp_v_per_m, 0.0, RangesOf(base.plant).max_command_v};
    s.reference = excitation.Scaled(1.0 / o.hold_kp_v_per_m);
  } else {
    s.controller = OpenLoopOptions{excitation};
  }
  return s;
}

}  // namespace

void ExperimentOptions::Validate() const {
  if (frequencies_hz.empty())
    throw std::invalid_argument("--freqs-hz: give at least one frequency");
  for (double f : frequencies_hz)
    if (!(f > 0.0) || !std::isfinite(f))
      throw std::invalid_argument(fmt::format("--freqs-hz: {:g} Hz must be > 0", f));
  // Each sine writes its own sine_<f>hz.csv and each line of a multisine is one frequency: a
  // repeated one would overwrite a record or count a line twice.
  std::vector<double> sorted = frequencies_hz;
  std::sort(sorted.begin(), sorted.end());
  if (const auto same = std::adjacent_find(sorted.begin(), sorted.end()); same != sorted.end())
    throw std::invalid_argument(
        fmt::format("--freqs-hz: {:g} Hz is given more than once; give distinct frequencies "
                    "(LO:HI:N needs LO < HI for N > 1)",
                    *same));
  if (!(amplitude_v > 0.0)) throw std::invalid_argument("--amplitude must be > 0 V");
  if (periods < 1) throw std::invalid_argument("--periods must be >= 1");
  if (!(settle_s >= 0.0)) throw std::invalid_argument("--settle-s must be >= 0");
  if (!(chirp_duration_s > 0.0)) throw std::invalid_argument("--duration-s must be > 0");
  if (!(hold_kp_v_per_m >= 0.0)) throw std::invalid_argument("--hold-kp must be >= 0");
  if (kind == ExcitationKind::kChirp && frequencies_hz.size() < 2)
    throw std::invalid_argument("a chirp needs two frequencies: from and to");
}

double CommonPeriod(const std::vector<double>& frequencies_hz) {
  const double f_min = *std::min_element(frequencies_hz.begin(), frequencies_hz.end());
  for (int k = 1; k <= 1000; ++k) {
    const double period = k / f_min;
    const bool whole = std::all_of(frequencies_hz.begin(), frequencies_hz.end(), [&](double f) {
      const double cycles = f * period;
      return std::abs(cycles - std::round(cycles)) < 1e-6 * cycles;
    });
    if (whole) return period;
  }
  throw std::invalid_argument("the multisine's lines have no common period within 1000 periods");
}

std::vector<ExperimentRun> PlanExperiment(const Scenario& base, const ExperimentOptions& o) {
  o.Validate();
  // A command above the valve's maximum is clipped by the plant: the record would no longer be
  // the response to the excitation it names, and the fit would be of the saturation.
  const double max_v = RangesOf(base.plant).max_command_v;
  if (o.amplitude_v > max_v)
    throw std::invalid_argument(fmt::format(
        "--amplitude {:g} V: above the valve's maximum command {:g} V (plant.max_command_v); "
        "allowed: (0, {:g}] V",
        o.amplitude_v, max_v, max_v));
  const double nyquist_hz = 0.5 / base.output_step_s;
  for (double f : o.frequencies_hz)
    if (!(f < nyquist_hz))
      throw std::invalid_argument(
          fmt::format("--freqs-hz: {:g} Hz is not below the Nyquist frequency {:g} Hz of the "
                      "output step {:g} s; "
                      "allowed: (0, {:g}) Hz",
                      f, nyquist_hz, base.output_step_s, nyquist_hz));
  std::vector<ExperimentRun> runs;
  // Durations land on the output grid, so the record ends after whole periods.
  const auto on_grid = [&](double t) {
    return std::ceil(t / base.output_step_s - 1e-9) * base.output_step_s;
  };
  switch (o.kind) {
    case ExcitationKind::kSine:
      for (double f : o.frequencies_hz) {
        const Reference u = Reference::Multisine({0.0, {{o.amplitude_v, f, 0.0}}, 0.0});
        const double duration = on_grid(o.settle_s + o.periods / f);
        runs.push_back({fmt::format("sine_{:g}hz", f), f, Driven(base, u, o, duration)});
      }
      break;
    case ExcitationKind::kMultisine: {
      const Reference u = Reference::Multisine(SchroederMultisine(o.frequencies_hz, o.amplitude_v));
      const double duration = on_grid(o.settle_s + o.periods * CommonPeriod(o.frequencies_hz));
      runs.push_back({"multisine",
                      *std::min_element(o.frequencies_hz.begin(), o.frequencies_hz.end()),
                      Driven(base, u, o, duration)});
      break;
    }
    case ExcitationKind::kChirp: {
      const auto [lo, hi] = std::minmax_element(o.frequencies_hz.begin(), o.frequencies_hz.end());
      const Reference u = Reference::Chirp({0.0, o.amplitude_v, *lo, *hi, o.chirp_duration_s, 0.0});
      runs.push_back({"chirp", *lo, Driven(base, u, o, on_grid(o.chirp_duration_s))});
      break;
    }
  }
  return runs;
}

}  // namespace hydroservo
