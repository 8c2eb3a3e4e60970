// simulate and experiment: runs without the GIL; signals as numpy arrays, metrics and counters as
// the CLI's metrics.json holds them.

#include <chrono>
#include <optional>
#include <stdexcept>

#include <fmt/format.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "convert.h"
#include "io/metrics_json.h"
#include "io/run_metrics_json.h"
#include "py_scenario.h"
#include "simulation/experiment.h"
#include "simulation/metrics.h"
#include "simulation/result_warnings.h"
#include "simulation/simulator.h"

namespace hydroservo::python {
namespace {

struct Run {
  SimulationResult result;
  nlohmann::ordered_json metrics;
};

// Ctrl-C: every this many output instants the run takes the GIL back for a moment and asks
// Python for a pending signal; a KeyboardInterrupt then unwinds the run.
constexpr long kOutputsPerSignalCheck = 2000;

// Call without the GIL. A run that stops returns its status, message, end time and counters in
// place of the metrics (the wrapper raises them as hydroservo.SimulationError); Ctrl-C raises
// Python's own KeyboardInterrupt.
Run SimulateAndMeasure(const Scenario& s) {
  long outputs = 0;
  std::optional<py::error_already_set> interrupt;
  SimulateOptions options{.return_stopped_run = true};
  options.poll = [&outputs, &interrupt] {
    if (++outputs % kOutputsPerSignalCheck != 0) return;
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() == 0) return;
    interrupt.emplace();  // takes the pending KeyboardInterrupt
    throw std::runtime_error("interrupted");
  };
  Run run{Simulate(s, options), {}};
  if (interrupt) throw *interrupt;
  if (!run.result.completed()) {
    run.metrics["status"] = TerminationStatusName(run.result.status);
    run.metrics["message"] = run.result.message;
    run.metrics["end_time_s"] = run.result.end_time_s;
    run.metrics["solver"] =
        MetricsToJson({}, run.result.counters, run.result.counters.method)["solver"];
    return run;
  }
  const RunMetrics m = ComputeMetrics(run.result.signals, s.reference, s.tracks_reference());
  run.metrics = RunMetricsJson(s, run.result, m);
  // What `simulate` prints on stderr, for the wrapper to raise as Python warnings.
  nlohmann::ordered_json warnings = nlohmann::ordered_json::array();
  for (const std::string& w : RunWarnings(s)) warnings.push_back(w);
  for (const std::string& w : ResultWarnings(s, run.result)) warnings.push_back(w);
  run.metrics["warnings"] = warnings;
  return run;
}

// (signal names, {name: array}, metrics.json as a dict)
py::tuple ToPython(const Run& run) {
  const SimulationResult& r = run.result;
  py::list names;
  py::dict signals;
  for (std::size_t j = 0; j < r.signals.names().size(); ++j) {
    names.append(r.signals.names()[j]);
    signals[py::str(r.signals.names()[j])] = ToArray(r.signals.Column(static_cast<int>(j)));
  }
  return py::make_tuple(names, signals, JsonToPython(run.metrics));
}

py::tuple SimulateScenario(const PyScenario& s) {
  Run run;
  {
    py::gil_scoped_release release;
    run = SimulateAndMeasure(s.scenario);
  }
  return ToPython(run);
}

// Wall time (s) of one SimulateAndMeasure in C++, for the overhead benchmark (bench_overhead.py).
double TimeSimulate(const PyScenario& s) {
  py::gil_scoped_release release;
  const auto start = std::chrono::steady_clock::now();
  const Run run = SimulateAndMeasure(s.scenario);
  const auto end = std::chrono::steady_clock::now();
  return run.result.signals.empty() ? -1.0 : std::chrono::duration<double>(end - start).count();
}

// The CLI's experiment: [(run name, frequency_hz, names, signals, metrics)].
py::list Experiment(const PyScenario& s, const std::string& signal,
                    const py::handle& frequencies_hz, double amplitude_v, int periods,
                    double settle_s, double chirp_duration_s, double hold_kp_v_per_m) {
  ExperimentOptions o;
  if (signal == "sine") {
    o.kind = ExcitationKind::kSine;
  } else if (signal == "multisine") {
    o.kind = ExcitationKind::kMultisine;
  } else if (signal == "chirp") {
    o.kind = ExcitationKind::kChirp;
  } else {
    throw py::value_error(
        fmt::format("signal {}: unknown; allowed: sine, multisine, chirp", signal));
  }
  o.frequencies_hz = FiniteVector(frequencies_hz, "frequencies_hz");
  o.amplitude_v = amplitude_v;
  o.periods = periods;
  o.settle_s = settle_s;
  o.chirp_duration_s = chirp_duration_s;
  o.hold_kp_v_per_m = hold_kp_v_per_m;
  const std::vector<ExperimentRun> plan = PlanExperiment(s.scenario, o);
  std::vector<Run> runs;
  {
    py::gil_scoped_release release;
    for (const ExperimentRun& e : plan) runs.push_back(SimulateAndMeasure(e.scenario));
  }
  py::list out;
  for (std::size_t i = 0; i < plan.size(); ++i) {
    const py::tuple t = ToPython(runs[i]);
    out.append(py::make_tuple(plan[i].name, plan[i].frequency_hz, t[0], t[1], t[2]));
  }
  return out;
}

}  // namespace

void BindSimulate(py::module_& m) {
  m.def("_simulate", &SimulateScenario, py::arg("scenario"));
  m.def("_time_simulate_s", &TimeSimulate, py::arg("scenario"));
  m.def("_experiment", &Experiment, py::arg("scenario"), py::arg("signal"),
        py::arg("frequencies_hz"), py::arg("amplitude_v"), py::arg("periods"), py::arg("settle_s"),
        py::arg("chirp_duration_s"), py::arg("hold_kp_v_per_m"));
}

}  // namespace hydroservo::python
