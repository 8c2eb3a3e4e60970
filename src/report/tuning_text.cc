#include "report/tuning_text.h"

#include <fmt/format.h>

namespace hydroservo {
namespace {

std::string Describe(const CheckFinding& f) {
  const char* which = f.run == CheckFinding::Run::kStep ? "scenario's step" : "press stroke";
  if (f.kind == CheckFinding::Kind::kStopped)
    return fmt::format("the {} stops: {}", which, f.stop_reason);
  return fmt::format("the {} ends in a sustained oscillation of {:.3g} mm at {:.3g} Hz", which,
                     1e3 * f.amplitude_m, f.frequency_hz);
}

// The findings that fail the check (limit_cycles false) or those inside the band, "; " between.
std::string List(const std::vector<CheckFinding>& findings, bool limit_cycles) {
  std::string out;
  for (const CheckFinding& f : findings)
    if ((f.kind == CheckFinding::Kind::kLimitCycle) == limit_cycles)
      out += (out.empty() ? "" : "; ") + Describe(f);
  return out;
}

std::string Raised(const SimulationCheck& c) {
  return fmt::format("every gain x{:.3g} (half the {:g} dB gain-margin floor)", c.raise_factor,
                     c.min_gain_margin_db);
}

}  // namespace

std::string SimulationCheckSummary(const SimulationCheck& c) {
  if (!c.ran) return "";
  std::string what = fmt::format(
      "the tuned gains{} on the {}press stroke, each held 1 s at its end",
      c.raised_fits ? " and " + Raised(c)
                    : fmt::format(" (every gain x{:.3g} does not fit the firmware's formats)",
                                  c.raise_factor),
      c.step_run ? "scenario's step and the " : "");
  if (!c.passed()) return what;
  // The tuned gains' limit cycles, else the raised gains'.
  std::string narrow = List(c.tuned, true);
  if (narrow.empty() && !List(c.raised, true).empty())
    narrow = fmt::format("with every gain x{:.3g}, {}", c.raise_factor, List(c.raised, true));
  return what + (narrow.empty() ? ": no sustained oscillation"
                                : fmt::format(": none wider than the 2 % settling band, but a "
                                              "limit cycle inside it ({})",
                                              narrow));
}

std::string SimulationCheckFailure(const SimulationCheck& c) {
  if (!c.ran || c.passed()) return "";
  const std::string cause =
      c.quantization_limit_cycle
          ? fmt::format(
                "; within two steps of the position ADC ({:.3g} mm: [sensor] adc_bits = {} over "
                "the {:g} mm stroke), a quantization limit cycle, which a finer ADC or lower gains "
                "shrink",
                1e3 * c.adc_step_m, c.adc_bits, 1e3 * c.stroke_m)
          : std::string();
  if (c.verdict == CheckVerdict::kTunedGainsFail)
    return fmt::format("by simulation, with the tuned gains {}{}", List(c.tuned, false), cause);
  return fmt::format(
      "by simulation, with {} {}: the margins of the linear models do not hold on the nonlinear "
      "loop{}",
      Raised(c), List(c.raised, false), cause);
}

std::string SearchSummary(const TuningResult& r) {
  const bool limit_reached = r.search_status == SearchStatus::kEvaluationLimit;
  if (!r.feasible && r.infeasibility.empty())
    return "the margins are met on every linear model, but the simulation check fails";
  if (!r.feasible)  // not "converged": COBYLA stops on its step, feasible or not
    return limit_reached
               ? fmt::format(
                     "no feasible gains within {} evaluations: the limit was reached before the "
                     "constraints were met; raise --max-evaluations",
                     r.max_evaluations)
               : "no feasible gains: the search ended outside the constraints, with each gain "
                 "kept within a factor of 20 of the starting design";
  if (!r.search_error.empty()) return "the search stopped: " + r.search_error;
  if (limit_reached)
    return r.kept_best_within_floors
               ? "the evaluation limit was reached; the best point within the floors is kept"
               : "the evaluation limit was reached";
  return "the search converged";
}

std::string TuningInfeasibility(const TuningResult& r) {
  return r.infeasibility.empty() ? SimulationCheckFailure(r.simulation_check) : r.infeasibility;
}

}  // namespace hydroservo
