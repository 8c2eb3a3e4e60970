#include "simulation/simulator.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "simulation/command_law.h"
#include "simulation/components.h"
#include "simulation/plant_integrator.h"

namespace hydroservo {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

ReferenceSample SampleOf(const Reference& r, double t_s) {
  return {r.Value(t_s), r.Rate(t_s), r.Acceleration(t_s)};
}

// Resolves a value per integrated state by name; a name no state has is refused.
StateVector ByName(const NamedValues& values, const std::vector<StateInfo>& states,
                   const char* what, double (*fallback)(const StateInfo&)) {
  StateVector v;
  v.fill(0.0);
  for (std::size_t i = 0; i < states.size(); ++i)
    v[i] = values.Find(states[i].name).value_or(fallback(states[i]));
  for (const auto& [name, value] : values.entries) {
    bool known = false;
    for (const StateInfo& s : states) known = known || s.name == name;
    if (!known) {
      std::vector<std::string_view> names;
      for (const StateInfo& s : states) names.push_back(s.name);
      throw std::invalid_argument(fmt::format("{} {}: the run has no such state; its states: {}",
                                              what, name, fmt::join(names, ", ")));
    }
  }
  return v;
}

StateVector InitialState(const Scenario& s, const std::vector<StateInfo>& states) {
  StateVector x = ByName(s.initial_state, states, "initial", [](const StateInfo&) { return 0.0; });
  for (double v : x)
    if (!std::isfinite(v)) throw std::invalid_argument("initial state must be finite");
  return x;
}

StateVector AbsoluteTolerances(const Scenario& s, const std::vector<StateInfo>& states) {
  // Unused entries stay 0 with zero error: any positive tolerance leaves them out of the norm.
  StateVector atol = ByName(s.solver.absolute_tolerance, states, "solver atol_",
                            [](const StateInfo& i) { return i.default_absolute_tolerance; });
  for (std::size_t i = 0; i < states.size(); ++i) atol[i] *= s.solver.absolute_tolerance_scale;
  for (std::size_t i = states.size(); i < atol.size(); ++i) atol[i] = 1.0;
  return atol;
}

// A continuous controller as the integrator's command law: its states follow the plant's.
class ContinuousAdapter final : public ContinuousCommand {
 public:
  ContinuousAdapter(const Plant& plant, const Controller& controller, const Reference& setpoint)
      : plant_(plant),
        controller_(controller),
        setpoint_(setpoint),
        offset_(plant.states().size()),
        count_(controller.continuous_states().size()) {}

  double Command(double t_s, const StateVector& x, PlantMode mode) const override {
    return controller_.Command(SampleOf(setpoint_, t_s), PlantSignals{&plant_, t_s, &x, mode},
                               {x.data() + offset_, count_});
  }
  void Derivatives(double t_s, const StateVector& x, PlantMode mode,
                   StateVector& dxdt) const override {
    if (count_ == 0) return;
    controller_.ContinuousDerivatives(
        SampleOf(setpoint_, t_s), PlantSignals{&plant_, t_s, &x, mode},
        {x.data() + offset_, count_}, {dxdt.data() + offset_, count_});
  }

 private:
  const Plant& plant_;
  const Controller& controller_;
  const Reference& setpoint_;
  std::size_t offset_, count_;
};

std::vector<std::string> ColumnNames(const Plant& plant) {
  std::vector<std::string> names{"t_s", "reference_m"};
  for (const StateInfo& s : plant.states()) names.emplace_back(s.name);
  names.emplace_back("command_v");
  for (const OutputInfo& o : plant.outputs()) names.emplace_back(o.name);
  return names;
}

struct Recorder {
  const Plant& plant;
  const Reference* reference;  // null in open loop
  SignalLog* log;
  std::vector<double>* row;

  void operator()(double t, const StateVector& x, PlantMode mode, const CommandLaw& law) const {
    std::vector<double>& r = *row;
    const std::size_t n = plant.states().size();
    r[0] = t;
    r[1] = reference ? reference->Value(t) : kNaN;
    for (std::size_t i = 0; i < n; ++i) r[2 + i] = x[i];
    r[2 + n] = law.Command(t, x, mode);
    for (std::size_t j = 0; j < plant.outputs().size(); ++j)
      r[3 + n + j] = plant.Output(static_cast<int>(j), t, x, mode);
    log->Append(r);
  }
};

void RunSampled(const Scenario& s, const Plant& plant, Controller& controller,
                const Reference& setpoint, PlantIntegrator& integrator) {
  const double period_s = controller.sample_period_s();
  SampledInput input{period_s,
                     [&](long k, const StateVector& x) {
                       const double t_k = static_cast<double>(k) * period_s;
                       return controller.Sample(k, SampleOf(setpoint, t_k),
                                                PlantSignals{&plant, t_k, &x, integrator.mode()});
                     },
                     [&]() { return controller.NextCommand(); }};
  integrator.RunSampled(s.duration_s, input);
}

void RunContinuous(const Scenario& s, const CommandLaw& law, const Reference& breaks,
                   PlantIntegrator& integrator) {
  for (double b : breaks.breakpoints_s()) {
    if (b <= integrator.time_s() || b >= s.duration_s) continue;
    integrator.AdvanceTo(b, law, true);
  }
  integrator.AdvanceTo(s.duration_s, law, true);
  integrator.EmitPending(law);
}

}  // namespace

void Scenario::Validate() const {
  hydroservo::Validate(plant);
  solver.Validate();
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
  if (duration_s / output_step_s > 1e8)
    throw std::invalid_argument(fmt::format(
        "simulation writes {:g} rows (duration_s / output_step_s); at most 1e8 are allowed",
        duration_s / output_step_s));
  if (closed_loop()) {
    // A position the piston cannot reach would leave it on its end stop, and the metrics of such
    // a run would measure the stop, not the loop.
    const ValueRange r = reference.Range(duration_s);
    const double half_m = plant.half_stroke_m;
    if (r.low < -half_m || r.high > half_m) {
      const bool low = r.low < -half_m;
      throw std::invalid_argument(fmt::format(
          "[reference]: the position reference reaches {0:g} m at t = {1:g} s, outside the stroke "
          "[-{2:g}, {2:g}] m (plant half_stroke_m = {2:g}): the piston would rest on its end stop",
          low ? r.low : r.high, low ? r.low_at_s : r.high_at_s, half_m));
    }
  }
  std::visit(
      [](const auto& c) {
        if constexpr (!std::is_same_v<std::decay_t<decltype(c)>, OpenLoopOptions>) c.Validate();
      },
      controller);
  // The components themselves: a controller that reads a signal the plant lacks, a state name the
  // run does not have, an initial state outside the plant's bounds.
  const std::unique_ptr<Plant> p = MakePlant(*this);
  const ControllerSetup c = MakeController(*this, *p);
  const std::vector<StateInfo> states = IntegratedStates(*p, *c.controller);
  const StateVector x0 = InitialState(*this, states);
  p->ValidateInitialState(x0);
  AbsoluteTolerances(*this, states);
}

Scenario DefaultScenario() { return Scenario{}; }

SimulationResult Simulate(const Scenario& s, bool record_signals) {
  s.Validate();
  const std::unique_ptr<Plant> plant = MakePlant(s);
  ControllerSetup setup = MakeController(s, *plant);
  const std::vector<StateInfo> states = IntegratedStates(*plant, *setup.controller);
  SimulationResult result;
  std::vector<double> row;
  PlantIntegrator::OutputSink sink;
  if (record_signals) {
    result.signals = SignalLog(ColumnNames(*plant));
    result.signals.reserve(static_cast<std::size_t>(s.duration_s / s.output_step_s) + 2);
    row.resize(result.signals.names().size());
    sink = Recorder{*plant, s.closed_loop() ? &s.reference : nullptr, &result.signals, &row};
  }
  const StateVector atol = AbsoluteTolerances(s, states);
  PlantIntegrator integrator(*plant, s.solver, atol, InitialState(s, states), s.output_step_s,
                             sink);
  if (setup.controller->sample_period_s() > 0.0) {
    RunSampled(s, *plant, *setup.controller, *setup.setpoint, integrator);
  } else {
    const ContinuousAdapter adapter(*plant, *setup.controller, *setup.setpoint);
    RunContinuous(s, CommandLaw{0.0, &adapter}, *setup.setpoint, integrator);
  }
  result.counters = integrator.counters();
  return result;
}

}  // namespace hydroservo
