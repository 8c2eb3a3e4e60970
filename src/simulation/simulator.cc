#include "simulation/simulator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include <fmt/format.h>

#include "model/signal_names.h"
#include "simulation/command_law.h"
#include "simulation/components.h"
#include "simulation/plant_integrator.h"
#include "simulation/simulation_error.h"

namespace hydroservo {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInfinity = std::numeric_limits<double>::infinity();

ReferenceSample SampleOf(const Reference& r, double t_s) {
  return {r.Value(t_s), r.Rate(t_s), r.Acceleration(t_s)};
}

// A continuous controller as the integrator's command law: its states follow the plant's.
class ContinuousAdapter final : public ContinuousCommand {
 public:
  ContinuousAdapter(const Plant& plant, const ContinuousController& controller,
                    const Reference& setpoint)
      : plant_(plant),
        controller_(controller),
        setpoint_(setpoint),
        offset_(plant.states().size()),
        count_(controller.continuous_states().size()) {}

  /// The end of the interval being integrated, a breakpoint of the setpoint: a stage evaluated
  /// there reads the setpoint's value just before it, the left limit of a step. The jumped value
  /// in the last stage of each attempt failed the error test until the step collapsed.
  void SetIntervalEnd(double end_s) { end_s_ = end_s; }

  double Command(double t_s, const StateVector& x, PlantMode mode) const override {
    return controller_.Command(SetpointAt(t_s), PlantSignals{&plant_, t_s, &x, mode},
                               {x.data() + offset_, count_});
  }
  void Derivatives(double t_s, const StateVector& x, PlantMode mode,
                   StateVector& dxdt) const override {
    if (count_ == 0) return;
    controller_.ContinuousDerivatives(SetpointAt(t_s), PlantSignals{&plant_, t_s, &x, mode},
                                      {x.data() + offset_, count_},
                                      {dxdt.data() + offset_, count_});
  }

 private:
  ReferenceSample SetpointAt(double t_s) const {
    return SampleOf(setpoint_, t_s < end_s_ ? t_s : std::nextafter(end_s_, -kInfinity));
  }

  const Plant& plant_;
  const ContinuousController& controller_;
  const Reference& setpoint_;
  std::size_t offset_, count_;
  double end_s_ = kInfinity;
};

std::vector<std::string> ColumnNames(const Plant& plant) {
  std::vector<std::string> names{signal_name::kTimeS, signal_name::kReferenceM};
  for (const StateInfo& s : plant.states()) names.emplace_back(s.name);
  names.emplace_back(signal_name::kCommandV);
  for (const OutputInfo& o : plant.outputs()) names.emplace_back(o.name);
  return names;
}

// The result's own log as a sink: the library's in-memory run.
class LogSink final : public SignalSink {
 public:
  explicit LogSink(SignalLog& log) : log_(log) {}
  void Begin(const std::vector<std::string>& names, std::size_t expected_rows) override {
    log_ = SignalLog(names);
    log_.reserve(expected_rows);
  }
  void Append(std::span<const double> row) override { log_.Append(row); }

 private:
  SignalLog& log_;
};

struct Recorder {
  const Plant& plant;
  const Reference* reference;  // null when the controller does not follow one
  SignalSink* sink;
  std::vector<double>* row;
  double* last_t_s;  // the time of the last row recorded, -inf before the first

  void operator()(double t, const StateVector& x, PlantMode mode, const CommandLaw& law) const {
    std::vector<double>& r = *row;
    const std::size_t n = plant.states().size();
    r[0] = t;
    r[1] = reference ? reference->Value(t) : kNaN;
    for (std::size_t i = 0; i < n; ++i) r[2 + i] = x[i];
    r[2 + n] = law.Command(t, x, mode);
    for (std::size_t j = 0; j < plant.outputs().size(); ++j)
      r[3 + n + j] = plant.Output(static_cast<int>(j), t, x, mode);
    sink->Append(r);
    *last_t_s = t;
  }
};

// A sampled controller as the integrator's input: its samples read the setpoint at t_k.
// `held_v` follows the command in force, for the row a stopped run ends with.
class SampledAdapter final : public SampledInput {
 public:
  SampledAdapter(const Plant& plant, const SampledController& controller, const Reference& setpoint,
                 DiscreteState& state, double& held_v)
      : plant_(plant),
        controller_(controller),
        setpoint_(setpoint),
        state_(state),
        period_s_(controller.sample_period_s()),
        held_v_(held_v) {}

  double period_s() const override { return period_s_; }
  double Sample(long k, const StateVector& x, PlantMode mode) override {
    const double t_k = static_cast<double>(k) * period_s_;
    return held_v_ = controller_.Sample(k, SampleOf(setpoint_, t_k),
                                        PlantSignals{&plant_, t_k, &x, mode}, state_);
  }
  std::optional<double> NextCommand() const override { return controller_.NextCommand(state_); }

 private:
  const Plant& plant_;
  const SampledController& controller_;
  const Reference& setpoint_;
  DiscreteState& state_;
  double period_s_;
  double& held_v_;
};

template <class Integrator>
void RunSampled(const Scenario& s, const Plant& plant, const SampledController& controller,
                const Reference& setpoint, Integrator& integrator, double& held_v) {
  // The controller's discrete state is the run's, created here in its initial state.
  DiscreteState state = controller.InitialState();
  SampledAdapter input(plant, controller, setpoint, state, held_v);
  integrator.RunSampled(s.duration_s, input);
}

template <class Integrator>
void RunContinuous(const Scenario& s, ContinuousAdapter& adapter, const Reference& breaks,
                   Integrator& integrator) {
  const CommandLaw law{0.0, &adapter};
  for (double b : breaks.breakpoints_s()) {
    if (b <= integrator.time_s() || b >= s.duration_s) continue;
    adapter.SetIntervalEnd(b);
    integrator.AdvanceTo(b, law, true);
  }
  adapter.SetIntervalEnd(kInfinity);
  integrator.AdvanceTo(s.duration_s, law, true);
  integrator.EmitPending(law);
}

// A run that stops at an instant where its input jumps or kinks (or within the sample that first
// reads it, `sample_window_s`: a sampled controller's period, none for a continuous one) stopped
// there because of it: say so, naming the table that sets it.
void NameTheInputJump(const Scenario& s, const Reference& setpoint, double sample_window_s,
                      SimulationError& e) {
  for (double b_s : setpoint.breakpoints_s()) {
    const double after_s = e.time_s() - b_s;
    if (after_s < -1e-12 * std::max(1.0, b_s) || after_s > std::max(sample_window_s, 1e-12 * b_s))
      continue;
    e.AddNote(fmt::format(
        "The {} changes abruptly at t = {:.9g} s (a step, or a ramp's corner, of [{}]), where "
        "the run stopped: a smaller jump, a ramp or looser tolerances let the solver across.",
        s.closed_loop() ? "position reference" : "valve command", b_s,
        s.closed_loop() ? "reference" : "command"));
    return;
  }
}

// What the caller's poll threw, in a run that returns its stop: told apart from the run's errors.
class PollStopped : public std::runtime_error {
 public:
  PollStopped(const std::string& what, double t_s) : std::runtime_error(what), time_s_(t_s) {}
  double time_s() const { return time_s_; }

 private:
  double time_s_;
};

}  // namespace

SimulationResult Simulate(const Scenario& s, const SimulateOptions& options) {
  // One plant and one controller: the ones the checks built; the MCU before them, which they use.
  AvrTargets own_targets;
  Components components =
      MakeComponents(s, options.avr_targets ? options.avr_targets : &own_targets);
  const std::unique_ptr<Plant>& plant = components.plant;
  ControllerSetup& setup = components.control;
  const std::vector<StateInfo>& states = components.states;
  SimulationResult result;
  std::vector<double> row;
  double last_t_s = -kInfinity;
  LogSink own_log(result.signals);
  SignalSink* const rows = options.signal_sink ? options.signal_sink : &own_log;
  // NaN where the controller does not follow the reference: open loop, and the press cycle,
  // which leaves it at contact for its own force and return setpoints.
  const Recorder recorder{*plant, s.tracks_reference() ? &s.reference : nullptr, rows, &row,
                          &last_t_s};
  PlantIntegrator::OutputSink sink;
  if (options.record_signals) {
    const std::vector<std::string> names = ColumnNames(*plant);
    rows->Begin(names, static_cast<std::size_t>(s.duration_s / s.output_step_s) + 2);
    row.resize(names.size());
    sink = recorder;
    // Only where the run records: a sink changes nothing of the stepping then. The row first: a
    // poll that stops the run leaves the log ending at its instant.
    if (options.poll)
      sink = [&recorder, &options](double t_s, const StateVector& x, PlantMode mode,
                                   const CommandLaw& law) {
        recorder(t_s, x, mode, law);
        if (!options.return_stopped_run) return options.poll();
        try {
          options.poll();
        } catch (const std::exception& e) {
          throw PollStopped(e.what(), t_s);
        }
      };
  }
  const StateVector& atol = components.start.absolute_tolerance;
  const StateVector& x0 = components.start.initial_state;
  // A sampled controller's command is held between its samples; a continuous one's varies.
  const SampledController* const sampled = setup.sampled.get();
  const double sample_window_s = sampled ? sampled->sample_period_s() : 0.0;
  result.solver =
      ChooseSolver(s.solver.method, *plant, x0, sampled ? sample_window_s : s.output_step_s,
                   /*command_held=*/sampled != nullptr);
  SolverOptions solver = s.solver;
  solver.method = result.solver.method;
  // Asked of the library directly (a test's reference), or chosen by auto.
  solver.spool_in_closed_form =
      (s.solver.spool_in_closed_form && sampled && solver.method == SolverMethod::kDopri5) ||
      result.solver.spool_in_closed_form;
  result.solver.spool_in_closed_form = solver.spool_in_closed_form;
  std::optional<ContinuousAdapter> adapter;
  if (setup.continuous) adapter.emplace(*plant, *setup.continuous, *setup.setpoint);
  double held_v = 0.0;
  // A run that stops keeps its story, and its log ends with a row at the stop.
  const auto stop = [&](TerminationStatus status, const char* message, double t_s,
                        const StateVector& x, PlantMode mode) {
    result.status = status;
    result.message = message;
    result.end_time_s = t_s;
    if (options.record_signals && last_t_s < t_s)
      recorder(t_s, x, mode, adapter ? CommandLaw{0.0, &*adapter} : CommandLaw{held_v, nullptr});
  };
  const auto run = [&](auto& integrator) {
    try {
      if (sampled) {
        RunSampled(s, *plant, *sampled, *setup.setpoint, integrator, held_v);
      } else {
        RunContinuous(s, *adapter, *setup.setpoint, integrator);
      }
      result.end_time_s = s.duration_s;
    } catch (SimulationError& e) {
      NameTheInputJump(s, *setup.setpoint, sample_window_s, e);
      if (!options.return_stopped_run) throw;
      stop(e.status(), e.what(), e.time_s(), e.state(), integrator.mode());
    } catch (const PollStopped& e) {
      stop(TerminationStatus::kStoppedByUser, e.what(), e.time_s(), integrator.state(),
           integrator.mode());
    }
    result.counters = integrator.counters();
  };
  PlantIntegrator integrator(*plant, solver, atol, x0, states.size(), s.output_step_s, sink);
  // The state the run starts from: InitialMode may have set a spool onto its stop.
  const StoredEnergies stored_at_start = plant->Stored(integrator.state());
  run(integrator);
  result.energy =
      MakeEnergyBalance(integrator.work_j(), stored_at_start, plant->Stored(integrator.state()));
  result.counters.method = solver.method;
  if (sampled) result.processor = sampled->processor_load();
  return result;
}

}  // namespace hydroservo
