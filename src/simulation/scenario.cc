#include "simulation/scenario.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <tuple>

#include <fmt/format.h>

#include "control/firmware_report.h"
#include "model/plausible_values.h"
#include "model/spool_valve.h"
#include "model/supplied_plant.h"
#include "simulation/components.h"
#include "simulation/scenario_firmware.h"
#include "simulation/solver_choice.h"

namespace hydroservo {

const PlantParameters& Scenario::RequirePaperPlant(std::string_view job) const {
  if (const PlantParameters* p = paper_plant()) return *p;
  throw std::invalid_argument(fmt::format(
      "{} needs the paper's plant, [plant] kind = \"load_pressure\"; this scenario's is \"{}\"",
      job, PlantKindName(plant)));
}

PlantParameters& Scenario::RequirePaperPlant(std::string_view job) {
  return const_cast<PlantParameters&>(std::as_const(*this).RequirePaperPlant(job));
}

void Scenario::Validate() const { MakeComponents(*this); }

void Scenario::ValidateOptions(const Plant& plant) const {
  solver.Validate();
  // rk4 beyond its stability limit on the spool gives numbers, not a divergence the checks
  // catch: the stop clamps what grows (w_e = 1e3 rad/s at zeta = 1e6 gave 29.6 mm after 2.9
  // million stop events, exit 0). The spool is linear, so its bound is exact; the rest of the
  // plant's stiffness varies along a run (a light mass at rest is far stiffer than in motion),
  // and a divergence there leaves the pressure bounds, which the integrator reports. rk4's step
  // is fixed_step_s cut to the outputs (and the samples, not counted here).
  if (solver.method == SolverMethod::kRk4 && plant.spool()) {
    const double step_s = std::min(solver.fixed_step_s, output_step_s);
    const double limit_s = kRk4StabilityBound * plant.spool()->response_time_s();
    if (step_s > limit_s)
      throw std::invalid_argument(fmt::format(
          "[solver] fixed_step_s: rk4 steps of {:g} s exceed its stability limit on the spool, "
          "{:g} times its response time of {:.3g} s (plant valve_natural_frequency_rad_s and "
          "valve_damping_ratio): shorten fixed_step_s to at most {:.3g} s, or use method = "
          "\"auto\"",
          step_s, kRk4StabilityBound, plant.spool()->response_time_s(), limit_s));
  }
  if (!(duration_s > 0.0) || !std::isfinite(duration_s))
    throw std::invalid_argument(
        fmt::format("simulation duration_s = {:g} must be > 0", duration_s));
  if (!(output_step_s > 0.0) || !std::isfinite(output_step_s))
    throw std::invalid_argument(
        fmt::format("simulation output_step_s = {:g} must be > 0", output_step_s));
  if (output_step_s > duration_s)
    throw std::invalid_argument(fmt::format(
        "simulation output_step_s = {:g} must not exceed duration_s = {:g}: the grid would hold "
        "the start alone",
        output_step_s, duration_s));
  if (!(max_output_bytes > 0.0))
    throw std::invalid_argument(
        fmt::format("simulation max_output_bytes = {:g} must be > 0", max_output_bytes));
  if (!(max_samples > 0.0))
    throw std::invalid_argument(
        fmt::format("simulation max_samples = {:g} must be > 0", max_samples));
  RequireBoundedWork(*this, plant);
  if (closed_loop()) {
    // A position the piston cannot reach would leave it on its end stop, and the metrics of such
    // a run would measure the stop, not the loop.
    const ValueRange r = reference.Range(duration_s);
    const double half_m = plant.ranges().half_stroke_m;
    if (r.low < -half_m || r.high > half_m) {
      const bool low = r.low < -half_m;
      // A file without [reference] runs the default's 39 mm step: say so, or the user looks for a
      // table the file does not have.
      const auto* step = std::get_if<StepShape>(&reference.shape());
      const bool built_in =
          step && step->initial == 0.0 && step->final == 0.039 && step->time_s == 0.0;
      throw std::invalid_argument(fmt::format(
          "[reference]: the position reference reaches {0:g} m at t = {1:g} s, outside the stroke "
          "[-{2:g}, {2:g}] m (plant half_stroke_m = {2:g}): the piston would rest on its end "
          "stop{3}",
          low ? r.low : r.high, low ? r.low_at_s : r.high_at_s, half_m,
          built_in ? "; it is the built-in 39 mm step a file without [reference] runs: give a "
                     "[reference] within the stroke"
                   : ""));
    }
  }
  std::visit(
      [](const auto& c) {
        if constexpr (!std::is_same_v<std::decay_t<decltype(c)>, OpenLoopOptions>) c.Validate();
      },
      controller);
}

namespace {

// A reference faster than the valve can move the piston: the loop runs saturated, lagging, and
// its tracking figures measure the valve.
std::optional<std::string> TooFastReference(const Scenario& s) {
  if (!s.tracks_reference() || s.reference.is_step()) return std::nullopt;
  const auto [extend_m_s, retract_m_s] = VisitPlantKind(
      s.plant, [](auto kind, const auto& o) { return decltype(kind)::FullOpeningSpeeds(o); });
  double fastest = 0.0, at_s = 0.0;
  const double step_s = std::min(1e-3, s.duration_s / 1000.0);
  for (double t = 0.0; t <= s.duration_s; t += step_s) {
    const double rate = s.reference.Rate(t);
    const double limit = rate >= 0.0 ? extend_m_s : retract_m_s;
    if (std::abs(rate) / limit > fastest) fastest = std::abs(rate) / limit, at_s = t;
  }
  if (!(fastest > 1.0)) return std::nullopt;
  const double rate = s.reference.Rate(at_s);
  return fmt::format(
      "[reference] moves at {:.4g} m/s at t = {:.4g} s, {:.0f} % of the {:.4g} m/s the fully open "
      "valve gives the unloaded piston {}: the loop runs saturated there and lags",
      rate, at_s, 100.0 * fastest, rate >= 0.0 ? extend_m_s : retract_m_s,
      rate >= 0.0 ? "extending" : "retracting");
}

}  // namespace

std::vector<std::string> RunWarnings(const Scenario& s) {
  // A datasheet value in the wrong unit is named as the user wrote it, first, before the model
  // keys it became (a bore of 63 "m" warned only of a 3117 m^2 area).
  std::vector<std::string> out;
  const CatalogInputs& c = s.plant_catalog;
  for (const auto& [key, value, most, unit, slip, scale] :
       {std::tuple{"bore_m", c.bore_m, 1.0, "m", "mm", 1e-3},
        std::tuple{"rod_diameter_m", c.rod_diameter_m, 1.0, "m", "mm", 1e-3},
        std::tuple{"stroke_m", c.stroke_m, 10.0, "m", "mm", 1e-3},
        std::tuple{"rated_flow_m3_per_s", c.rated_flow_m3_per_s, 0.1, "m^3/s", "L/min", 1.0 / 6e4}})
    if (value && *value > most)
      out.push_back(fmt::format(
          "[plant] {} = {:g} {} is above {:g} {}, beyond any real servo press: {} typed as {}? "
          "({:g} {} = {:g} {})",
          key, *value, unit, most, unit, slip, unit, *value, slip, *value * scale, unit));
  for (std::string& w : VisitPlantKind(s.plant, [](auto kind, const auto&o) {
         return ImplausibleValues(decltype(kind)::Table(), decltype(kind)::ParametersOf(o));
       }))
    out.push_back(std::move(w));
  if (const std::optional<std::string> fast = TooFastReference(s)) out.push_back(*fast);
  if (s.supply.kind != SupplyKind::kConstant)
    if (auto leak = LeakageLimitsSupply(s.supply.pump, SupplyContextOf(s.plant)))
      out.push_back(*leak);
  if (const std::optional<FirmwareGains> firmware = RunFirmwareGains(s))
    for (const std::string& w : FirmwareWarnings(*firmware)) out.push_back("firmware: " + w);
  const auto* open = std::get_if<OpenLoopOptions>(&s.controller);
  if (open == nullptr) return out;
  const ValueRange r = open->command_v.Range(s.duration_s);
  const double max_v = RangesOf(s.plant).max_command_v;
  if (r.low >= -max_v && r.high <= max_v) return out;
  out.push_back(fmt::format(
      "[command] spans [{:g}, {:g}] V over the run, beyond the valve's full opening at +-{:g} V "
      "(plant max_command_v): the valve gets at most that, signals.csv's command_v the command "
      "as given",
      r.low, r.high, max_v));
  return out;
}

Scenario DefaultScenario() { return Scenario{}; }

}  // namespace hydroservo
