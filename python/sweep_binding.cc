// sweep, compare, tune: the studies, run without the GIL. A sweep checks for Ctrl-C after every
// run it hands back and stops cleanly (the runs under way finish, none starts).

#include <cmath>

#include <fmt/format.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "convert.h"
#include "io/echo.h"
#include "py_scenario.h"
#include "report/tuning_text.h"
#include "study/compare.h"
#include "study/sweep.h"
#include "study/tuning.h"

namespace hydroservo::python {
namespace {

double Or(const std::optional<double>& v) { return v.value_or(std::nan("")); }

py::array_t<std::int64_t> IntArray(const std::vector<std::int64_t>& v) {
  py::array_t<std::int64_t> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

// Columns as SweepHeader names them; NaN where a metric does not apply or the run failed.
// `stop_requested()` is true once the interpreter exits (hydroservo/__init__.py): the sweep then
// stops as on Ctrl-C, with SystemExit.
py::dict SweepScenario(const PyScenario& s, const py::dict& vary, int monte_carlo,
                       const py::dict& spread, bool corners, std::uint64_t seed, int jobs,
                       bool redesign, const py::function& stop_requested) {
  SweepOptions o;
  o.corners = corners;
  for (const auto& [k, v] : vary)
    o.grid.push_back({py::str(k).cast<std::string>(),
                      FiniteVector(v, "vary[" + py::str(k).cast<std::string>() + "]")});
  for (const auto& [k, v] : spread) {
    const std::string key = py::str(k).cast<std::string>();
    // REL, or (REL, SHAPE) as the command line's REL:SHAPE.
    py::object rel = py::reinterpret_borrow<py::object>(v);
    SpreadShape shape = SpreadShape::kNormal;
    if (py::isinstance<py::tuple>(v) && py::len(v) == 2 &&
        py::isinstance<py::str>(rel[py::int_(1)])) {
      shape =
          ParseSpreadShape("spread[" + CutEcho(key) + "]", rel[py::int_(1)].cast<std::string>());
      rel = rel[py::int_(0)];
    }
    if (py::isinstance<py::bool_>(rel) || !py::hasattr(rel, "__float__"))
      throw py::type_error(
          fmt::format("spread[{}] = {}: a relative standard deviation is a number, or (number, "
                      "shape) with shape normal, truncated_normal, uniform or lognormal",
                      CutEcho(key), CutEcho(py::repr(v).cast<std::string>())));
    o.spreads.push_back({key, py::float_(rel).cast<double>(), shape});
  }
  o.monte_carlo = monte_carlo;
  o.seed = seed;
  o.jobs = jobs;
  o.redesign = redesign;
  const SweepPlan plan(s.table, s.file, o);

  const std::size_t keys = plan.keys().size();
  std::vector<std::vector<double>> values(keys);
  std::vector<std::int64_t> index, steps, rhs;
  std::vector<double> rise, settling, overshoot, sse, speed, pressure, final_position, rms,
      max_error, pump_work, swing_m, swing_hz, cap_peak, rod_peak, force_peak, press_error,
      press_peak;
  std::vector<std::string> solvers, verdicts, press_verdicts, stops, errors;
  {
    py::gil_scoped_release release;
    RunSweep(s.table, s.file, plan, o, [&](SweepRow& row) {
      {
        py::gil_scoped_acquire acquire;
        if (PyErr_CheckSignals() != 0) throw py::error_already_set();
        if (stop_requested().cast<bool>()) {
          PyErr_SetString(PyExc_SystemExit, "the interpreter is exiting: the sweep stopped");
          throw py::error_already_set();
        }
      }
      index.push_back(row.index);
      for (std::size_t k = 0; k < keys; ++k) values[k].push_back(row.values[k]);
      const bool ok = row.metrics.has_value();
      const RunMetrics m = row.metrics.value_or(RunMetrics{});
      const double nan = std::nan("");
      rise.push_back(Or(m.rise_time_s));
      settling.push_back(Or(m.settling_time_s));
      overshoot.push_back(Or(m.overshoot_percent));
      sse.push_back(Or(m.steady_state_error_m));
      speed.push_back(ok ? m.peak_speed_m_s : nan);
      pressure.push_back(ok ? m.max_abs_load_pressure_pa : nan);
      final_position.push_back(ok ? m.final_position_m : nan);
      rms.push_back(Or(m.rms_tracking_error_m));
      max_error.push_back(Or(m.max_tracking_error_m));
      steps.push_back(row.steps);
      rhs.push_back(row.rhs_evaluations);
      solvers.push_back(row.solver);
      verdicts.push_back(RunVerdict(row));
      swing_m.push_back(m.oscillation ? m.oscillation->amplitude_m : nan);
      swing_hz.push_back(m.oscillation ? m.oscillation->frequency_hz : nan);
      pump_work.push_back(Or(row.pump_work_j));
      // sweep.csv's chamber and press columns, NaN where it leaves them empty.
      const std::optional<ForceMetrics>& f = row.force;
      const bool press = f && f->press;
      cap_peak.push_back(f ? f->max_cap_pressure_pa : nan);
      rod_peak.push_back(f ? f->max_rod_pressure_pa : nan);
      force_peak.push_back(f ? f->max_abs_piston_force_n : nan);
      press_error.push_back(press ? f->press->worst_error_n : nan);
      press_peak.push_back(press ? f->press->peak_force_n : nan);
      press_verdicts.push_back(row.press_verdict);
      stops.push_back(StopName(row));
      errors.push_back(row.error);
    });
  }
  py::dict out;
  out["run"] = IntArray(index);
  for (std::size_t k = 0; k < keys; ++k) out[py::str(plan.keys()[k])] = ToArray(values[k]);
  out["rise_time_s"] = ToArray(rise);
  out["settling_time_s"] = ToArray(settling);
  out["overshoot_percent"] = ToArray(overshoot);
  out["steady_state_error_m"] = ToArray(sse);
  out["peak_speed_m_s"] = ToArray(speed);
  out["max_abs_load_pressure_pa"] = ToArray(pressure);
  out["final_position_m"] = ToArray(final_position);
  out["rms_tracking_error_m"] = ToArray(rms);
  out["max_tracking_error_m"] = ToArray(max_error);
  out["steps"] = IntArray(steps);
  out["rhs_evaluations"] = IntArray(rhs);
  out["solver"] = py::cast(solvers);
  out["verdict"] = py::cast(verdicts);
  out["oscillation_amplitude_m"] = ToArray(swing_m);
  out["oscillation_frequency_hz"] = ToArray(swing_hz);
  out["pump_work_j"] = ToArray(pump_work);
  out["max_cap_pressure_pa"] = ToArray(cap_peak);
  out["max_rod_pressure_pa"] = ToArray(rod_peak);
  out["max_abs_piston_force_n"] = ToArray(force_peak);
  out["press_worst_error_n"] = ToArray(press_error);
  out["press_peak_force_n"] = ToArray(press_peak);
  out["press_verdict"] = py::cast(press_verdicts);
  out["stop"] = py::cast(stops);
  out["error"] = py::cast(errors);
  return out;
}

py::dict MetricsDict(const RunMetrics& m) {
  py::dict d;
  const auto opt = [](const std::optional<double>& v) {
    return v ? py::object(py::float_(*v)) : py::none();
  };
  d["rise_time_s"] = opt(m.rise_time_s);
  d["settling_time_s"] = opt(m.settling_time_s);
  d["overshoot_percent"] = opt(m.overshoot_percent);
  d["steady_state_error_m"] = opt(m.steady_state_error_m);
  d["peak_speed_m_s"] = m.peak_speed_m_s;
  d["max_abs_load_pressure_pa"] = m.max_abs_load_pressure_pa;
  d["final_position_m"] = m.final_position_m;
  d["rms_tracking_error_m"] = opt(m.rms_tracking_error_m);
  d["max_tracking_error_m"] = opt(m.max_tracking_error_m);
  return d;
}

py::list Compare(const PyScenario& s, const std::vector<std::string>& controllers) {
  std::vector<ComparisonRow> rows;
  {
    py::gil_scoped_release release;
    rows = CompareControllers(
        s.scenario, controllers.empty() ? DefaultComparedControllers(s.scenario) : controllers);
  }
  py::list out;
  for (const ComparisonRow& r : rows) {
    py::dict d;
    d["controller"] = r.controller;
    d["origin"] = r.origin;
    py::dict gains;
    for (const auto& [key, value] : r.gains.entries) gains[py::str(key)] = value;
    d["gains"] = gains;
    d["step_verdict"] = r.step_verdict;
    d["step"] = MetricsDict(r.step);
    d["press"] = MetricsDict(r.press);
    d["control_effort_v"] = r.control_effort_v;
    out.append(d);
  }
  return out;
}

py::dict TuneScenario(const PyScenario& s, const std::string& controller, double min_gain_margin_db,
                      double min_phase_margin_deg, int max_evaluations, const std::string& loop) {
  TuningOptions o{controller,      min_gain_margin_db,    min_phase_margin_deg,
                  max_evaluations, ParseTuningLoop(loop), {}};
  o.Validate();
  TuningResult r;
  {
    py::gil_scoped_release release;
    r = Tune(s.scenario, o);
  }
  py::dict d;
  d["loop"] = ToString(r.loop);
  d["controller"] = ToString(r.controller);
  d["kind"] = r.kind;
  for (const TunedGain& g : r.gains) {
    d[py::str(g.key)] = g.tuned;
    d[py::str("initial_" + g.key)] = g.start;
  }
  if (r.loop == TuningLoop::kPosition) {
    d["kp_v_per_m"] = r.kp_v_per_m;
    d["ki_v_per_m_s"] = r.ki_v_per_m_s;
    d["kd_v_s_per_m"] = r.kd_v_s_per_m;
    d["initial_kp_v_per_m"] = r.initial_kp;
    d["initial_ki_v_per_m_s"] = r.initial_ki;
    d["initial_kd_v_s_per_m"] = r.initial_kd;
  }
  d["objective"] = r.objective;
  d["initial_objective"] = r.initial_objective;
  d["gain_margin_db"] = r.gain_margin_db;
  d["phase_crossover_rad_s"] = r.phase_crossover_rad_s;
  d["phase_margin_deg"] = r.phase_margin_deg;
  d["gain_crossover_rad_s"] = r.gain_crossover_rad_s;
  d["delay_margin_s"] = r.delay_margin_s;
  d["sample_period_s"] = r.sample_period_s;  // 0: continuous, margins of C(s) G(s)
  py::list models;
  for (const ModelMargins& m : r.models) {
    py::dict md;
    md["model"] = m.label;
    md["gain_margin_db"] = m.gain_margin_db;
    md["phase_crossover_rad_s"] = m.phase_crossover_rad_s;
    md["phase_margin_deg"] = m.phase_margin_deg;
    md["gain_crossover_rad_s"] = m.gain_crossover_rad_s;
    md["delay_margin_s"] = m.delay_margin_s;
    md["closed_loop_stable"] = m.closed_loop_stable;
    md["least_damping_ratio"] = m.least_damping_ratio;
    md["least_damped_rad_s"] = m.least_damped_rad_s;
    md["least_damped_loop_peak_db"] = m.least_damped_loop_peak_db;
    models.append(md);
  }
  d["models"] = models;
  d["closed_loop_stable"] = r.closed_loop_stable;
  d["feasible"] = r.feasible;
  d["infeasibility"] = TuningInfeasibility(r);
  d["simulation_check"] = SimulationCheckSummary(r.simulation_check);
  d["evaluations"] = r.evaluations;
  d["search_status"] = ToString(r.search_status);
  d["message"] = SearchSummary(r);
  d["notes"] = r.notes;
  return d;
}

}  // namespace

void BindSweep(py::module_& m) {
  m.def("_sweep", &SweepScenario, py::arg("scenario"), py::arg("vary"), py::arg("monte_carlo"),
        py::arg("spread"), py::arg("corners"), py::arg("seed"), py::arg("jobs"),
        py::arg("redesign"), py::arg("stop_requested"));
  m.def("_compare", &Compare, py::arg("scenario"), py::arg("controllers"));
  m.def("_tune", &TuneScenario, py::arg("scenario"), py::arg("controller"),
        py::arg("min_gain_margin_db"), py::arg("min_phase_margin_deg"), py::arg("max_evaluations"),
        py::arg("loop"));
}

}  // namespace hydroservo::python
