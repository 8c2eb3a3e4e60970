// params, linearize, analyze, step_response, bode, c2d: the linear-analysis side, its numbers as
// numpy arrays and dicts. Coefficients highest power first, as numpy.polyval and scipy.signal.

#include <cmath>
#include <memory>
#include <optional>

#include <fmt/format.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "convert.h"
#include "linear/discretize.h"
#include "linear/frequency_response.h"
#include "linear/pole_placement.h"
#include "linear/routh.h"
#include "linear/time_response.h"
#include "model/linearize.h"
#include "model/plant_description.h"
#include "model/plant_linearization.h"
#include "py_scenario.h"
#include "simulation/components.h"

namespace hydroservo::python {
namespace {

py::object NumberOrNone(double v) {
  return std::isfinite(v) ? py::object(py::float_(v)) : py::none();
}

py::array_t<double> Matrix(const Eigen::MatrixXd& m) {
  py::array_t<double> a({static_cast<py::ssize_t>(m.rows()), static_cast<py::ssize_t>(m.cols())});
  auto v = a.mutable_unchecked<2>();
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j) v(i, j) = m(i, j);
  return a;
}

py::array_t<double> Coefficients(const Polynomial& p) { return ToArray(p.coefficients()); }

TransferFunction MakeTf(const py::handle& num, const py::handle& den, double ts = 0.0) {
  return TransferFunction(Polynomial(FiniteVector(num, "num")),
                          Polynomial(FiniteVector(den, "den")), ts);
}

// The keys of `hydroservo params --json` but "source".
py::dict Params(const PyScenario& s, double spool_position_m, double load_pressure_pa) {
  const PlantDescription d = DescribePlant(s.scenario.plant, {spool_position_m, load_pressure_pa});
  py::dict parameters, units, derived;
  for (const ParameterRow& r : d.parameters) {
    parameters[py::str(std::string(r.key))] = r.value;
    units[py::str(std::string(r.key))] = std::string(r.unit);
  }
  for (const DerivedSection& section : d.derived) {
    for (const DerivedRow& r : section.inputs) derived[py::str(r.key)] = r.value;
    for (const DerivedRow& r : section.rows) derived[py::str(r.key)] = r.value;
  }
  py::dict out;
  out["kind"] = std::string(d.kind);
  out["parameters"] = parameters;
  out["units"] = units;
  out["derived"] = derived;
  return out;
}

// An output's transfer function as `analyze --output` prints it: num, den and its unit per V.
py::dict OutputDict(const LinearOutput& output, const TransferFunction& g) {
  py::dict d;
  d["num"] = Coefficients(g.num());
  d["den"] = Coefficients(g.den());
  d["unit"] = fmt::format("{}/V", output.unit);
  return d;
}

// The two-chamber plant (any plant but the paper's) as `analyze --linearize` takes it: the steady
// motion through position_m at velocity_m_s (FindSteadyMotion), linearized there (LinearizePlant).
py::dict LinearizeGeneral(const Scenario& s, std::optional<double> spool_position_m,
                          std::optional<double> load_pressure_pa, std::optional<double> position_m,
                          double velocity_m_s) {
  const std::unique_ptr<Plant> plant = MakePlant(s);
  if (spool_position_m || load_pressure_pa)
    throw py::value_error(fmt::format(
        "spool_position_m and load_pressure_pa set the paper's plant's operating point; the {} "
        "plant is linearized at the steady motion position_m, velocity_m_s, whose spool position "
        "and pressures follow",
        plant->kind()));
  if (!std::isfinite(velocity_m_s) || (position_m && !std::isfinite(*position_m)))
    throw py::value_error("velocity_m_s and position_m must be finite numbers");
  const std::vector<StateInfo> states(plant->states().begin(), plant->states().end());
  PlantLinearization lin;
  {
    py::gil_scoped_release release;
    lin = LinearizePlant(*plant, FindSteadyMotion(*plant, InitialState(s, *plant, states),
                                                  position_m.value_or(0.0), velocity_m_s));
  }
  py::dict point;
  for (std::size_t i = 0; i < states.size(); ++i)
    point[py::str(std::string(states[i].name))] = lin.point.x[i];
  point["command_v"] = lin.point.command_v;
  point["newton_iterations"] = lin.point.newton_iterations;
  py::list warnings;
  if (lin.one_sided) warnings.append(*lin.one_sided);
  py::dict outputs;
  for (const LinearOutput& output : LinearOutputs())
    if (plant->SignalIndex(output.signal) >= 0)
      outputs[py::str(std::string(output.name))] = OutputDict(
          output,
          output.name == "position" ? lin.full : OutputTransfer(*plant, lin, output.signal));
  py::list names;
  for (const StateInfo& state : states) names.append(std::string(state.name));
  py::dict out;
  out["kind"] = std::string(plant->kind());
  out["A"] = Matrix(lin.model.a);
  out["B"] = Matrix(lin.model.b);
  out["C"] = Matrix(lin.model.c);
  out["D"] = Matrix(lin.model.d);
  out["num"] = Coefficients(lin.full.num());
  out["den"] = Coefficients(lin.full.den());
  out["states"] = names;
  out["operating_point"] = point;
  out["warnings"] = warnings;
  out["outputs"] = outputs;
  return out;
}

py::dict LinearizeScenario(const PyScenario& s, std::optional<double> spool_position_m,
                           std::optional<double> load_pressure_pa, std::optional<double> position_m,
                           double velocity_m_s) {
  if (!s.scenario.paper_plant())
    return LinearizeGeneral(s.scenario, spool_position_m, load_pressure_pa, position_m,
                            velocity_m_s);
  if (position_m)
    throw py::value_error(
        "position_m sets the two-chamber plant's operating point; the paper's plant does not "
        "depend on the position and is linearized at spool_position_m, load_pressure_pa, "
        "velocity_m_s");
  const Linearization lin =
      Linearize(s.scenario.RequirePaperPlant("linearize"),
                {spool_position_m.value_or(0.0), load_pressure_pa.value_or(0.0), velocity_m_s});
  py::dict out;
  out["A"] = Matrix(lin.model.a);
  out["B"] = Matrix(lin.model.b);
  out["C"] = Matrix(lin.model.c);
  out["D"] = Matrix(lin.model.d);
  out["num"] = Coefficients(lin.full.num());
  out["den"] = Coefficients(lin.full.den());
  out["third_order_num"] = Coefficients(lin.third_order.num());
  out["third_order_den"] = Coefficients(lin.third_order.den());
  out["velocity_gain_m_s_per_v"] = lin.velocity_gain_m_s_per_v;
  out["flow_gain_m2_s"] = lin.flow_gain_m2_s;
  out["flow_pressure_m3_per_s_pa"] = lin.flow_pressure_m3_per_s_pa;
  out["friction_slope_n_s_per_m"] = lin.friction_slope_n_s_per_m;
  out["hydraulic_natural_frequency_rad_s"] = lin.hydraulic_natural_frequency_rad_s;
  out["hydraulic_damping_ratio"] = lin.hydraulic_damping_ratio;
  out["separation"] = lin.separation;
  out["third_order_fair"] = lin.third_order_fair;
  py::dict outputs;
  for (const LinearOutput& output : LinearOutputs()) {
    if (output.name == "position") outputs["position"] = OutputDict(output, lin.full);
    if (output.name == "force") outputs["force"] = OutputDict(output, lin.force);
    if (output.name == "load_pressure")
      outputs["load_pressure"] = OutputDict(output, lin.load_pressure);
  }
  out["outputs"] = outputs;
  out["kind"] = "load_pressure";
  return out;
}

py::dict StepDict(const TransferFunction& g, const StepInfoOptions& o) {
  const StepInfo s = ComputeStepInfo(g, o);
  py::dict d;
  d["bounded"] = s.bounded;
  const bool b = s.bounded;
  d["rise_time_s"] = b ? NumberOrNone(s.rise_time_s) : py::none();
  d["settling_time_s"] = b ? NumberOrNone(s.settling_time_s) : py::none();
  d["overshoot_percent"] = b ? NumberOrNone(s.overshoot_percent) : py::none();
  d["undershoot_percent"] = b ? NumberOrNone(s.undershoot_percent) : py::none();
  d["peak"] = b ? NumberOrNone(s.peak) : py::none();
  d["peak_time_s"] = b ? NumberOrNone(s.peak_time_s) : py::none();
  d["steady_state"] = b ? NumberOrNone(s.steady_state) : py::none();
  return d;
}

py::list CrossingList(const std::vector<Crossing>& crossings) {
  py::list l;
  for (const Crossing& c : crossings) l.append(py::make_tuple(c.frequency_rad_s, c.margin));
  return l;
}

py::dict Describe(const TransferFunction& g, const StepInfoOptions& o, bool margins) {
  py::dict d;
  d["transfer_function"] = g.ToString();
  d["num"] = Coefficients(g.num());
  d["den"] = Coefficients(g.den());
  d["poles"] = ToComplexArray(g.Poles());
  d["zeros"] = ToComplexArray(g.Zeros());
  d["stable"] = g.IsStable();
  d["dc_gain"] = NumberOrNone(g.DcGain());
  d["step"] = StepDict(g, o);
  if (!margins) return d;
  const Margins m = ComputeMargins(g);
  py::dict md;
  md["gain_margin_db"] = NumberOrNone(m.gain_margin_db());
  md["phase_crossover_rad_s"] = NumberOrNone(m.phase_crossover_rad_s());
  md["phase_margin_deg"] = NumberOrNone(m.phase_margin_deg());
  md["gain_crossover_rad_s"] = NumberOrNone(m.gain_crossover_rad_s());
  md["delay_margin_s"] = NumberOrNone(m.delay_margin_s());
  md["all_gain_margins"] = CrossingList(m.gain_margins_db);
  md["all_phase_margins"] = CrossingList(m.phase_margins_deg);
  d["margins"] = md;
  return d;
}

std::optional<PidTransfer> Controller(const py::object& c) {
  if (c.is_none()) return std::nullopt;
  if (!py::isinstance<py::dict>(c))
    throw py::type_error("controller: a dict of kp, ki, kd (V/m, V/(m s), V s/m) and tf_s");
  PidTransfer pid;
  for (const auto& [k, v] : c.cast<py::dict>()) {
    const std::string key = py::str(k).cast<std::string>();
    const double x = py::float_(py::reinterpret_borrow<py::object>(v)).cast<double>();
    if (!std::isfinite(x))
      throw py::value_error(fmt::format("controller: {} = {}: must be a finite number", key, x));
    if (key == "kp") {
      pid.kp = x;
    } else if (key == "ki") {
      pid.ki = x;
    } else if (key == "kd") {
      pid.kd = x;
    } else if (key == "tf_s") {
      if (x < 0) throw py::value_error("controller: the derivative filter tf_s must be >= 0");
      pid.tf_s = x;
    } else {
      throw py::value_error(
          fmt::format("controller: unknown key {}; allowed: kp, ki, kd, tf_s", key));
    }
  }
  return pid;
}

StepInfoOptions StepOptions(std::pair<double, double> rise, double settling) {
  if (!(rise.first >= 0.0 && rise.first < rise.second && rise.second <= 1.0))
    throw py::value_error("rise_limits takes (LOW, HIGH) with 0 <= LOW < HIGH <= 1");
  if (!(settling > 0.0 && settling < 1.0))
    throw py::value_error("settling_threshold must lie in (0, 1)");
  return {rise.first, rise.second, settling};
}

py::dict Analyze(const py::handle& num, const py::handle& den, const py::object& controller,
                 std::pair<double, double> rise_limits, double settling_threshold) {
  const TransferFunction plant = MakeTf(num, den);
  const std::optional<PidTransfer> c = Controller(controller);
  const StepInfoOptions o = StepOptions(rise_limits, settling_threshold);
  const TransferFunction loop = c ? LoopTransfer(*c, plant) : plant;
  const TransferFunction closed = Feedback(loop);
  py::dict out;
  out["open_loop"] = Describe(loop, o, true);
  out["closed_loop"] = Describe(closed, o, false);
  const RouthTable routh = Routh(closed.den());
  py::dict r;
  r["stable"] = routh.stable;
  r["rhp_roots"] = routh.rhp_roots;
  r["special_case"] = routh.special_case;
  const bool third_order = plant.den().degree() == 3 && plant.num().degree() == 0;
  if (c && c->ki == 0.0 && c->tf_s == 0.0 && third_order) {
    const auto range = PdStableKpRange(plant, c->kd);
    r["kp_stable_range"] = range ? py::object(py::make_tuple(range->min, range->max)) : py::none();
  }
  out["routh"] = r;
  return out;
}

py::tuple Step(const py::handle& num, const py::handle& den, std::optional<double> t_final_s,
               int points) {
  const TransferFunction g = MakeTf(num, den);
  if (t_final_s && !(*t_final_s > 0.0 && std::isfinite(*t_final_s)))
    throw py::value_error(fmt::format("t_final_s = {}: must be > 0", *t_final_s));
  if (points < 2 || points > 10'000'000)
    throw py::value_error(fmt::format("points = {}: must lie in [2, 1e7]", points));
  const TimeResponse r = StepResponse(g, t_final_s.value_or(DefaultFinalTime(g)), points);
  return py::make_tuple(ToArray(r.t_s), ToArray(r.y));
}

py::tuple BodeResponse(const py::handle& num, const py::handle& den, const py::handle& w) {
  const TransferFunction g = MakeTf(num, den);
  const std::vector<double> w_rad_s = FiniteVector(w, "w_rad_s");
  for (std::size_t i = 0; i < w_rad_s.size(); ++i)
    if (!(w_rad_s[i] > 0.0))
      throw py::value_error(
          fmt::format("w_rad_s[{}] = {}: frequencies must be > 0", i, w_rad_s[i]));
  const std::vector<BodePoint> b = Bode(g, w_rad_s);
  std::vector<double> mag(b.size()), phase(b.size());
  for (std::size_t i = 0; i < b.size(); ++i) {
    mag[i] = b[i].magnitude_db;
    phase[i] = b[i].phase_deg;
  }
  return py::make_tuple(ToArray(mag), ToArray(phase));
}

py::tuple Discretize(const py::handle& num, const py::handle& den, double sample_time_s,
                     std::string method, double prewarp_rad_s) {
  if (method == "bilinear") method = "tustin";  // scipy.signal's name for it
  if (prewarp_rad_s != 0.0 && method != "tustin")
    throw py::value_error("prewarp_rad_s goes with method \"tustin\"");
  const TransferFunction d =
      C2d(MakeTf(num, den), sample_time_s, ParseDiscretizationMethod(method), prewarp_rad_s)
          .Normalized();
  return py::make_tuple(Coefficients(d.num()), Coefficients(d.den()));
}

}  // namespace

void BindLinear(py::module_& m) {
  m.def("_params", &Params, py::arg("scenario"), py::arg("spool_position_m"),
        py::arg("load_pressure_pa"));
  m.def("_linearize", &LinearizeScenario, py::arg("scenario"), py::arg("spool_position_m"),
        py::arg("load_pressure_pa"), py::arg("position_m"), py::arg("velocity_m_s"));
  m.def("_analyze", &Analyze, py::arg("num"), py::arg("den"), py::arg("controller"),
        py::arg("rise_limits"), py::arg("settling_threshold"));
  m.def("_step_response", &Step, py::arg("num"), py::arg("den"), py::arg("t_final_s"),
        py::arg("points"));
  m.def("_bode", &BodeResponse, py::arg("num"), py::arg("den"), py::arg("w_rad_s"));
  m.def("_c2d", &Discretize, py::arg("num"), py::arg("den"), py::arg("sample_time_s"),
        py::arg("method"), py::arg("prewarp_rad_s"));
}

}  // namespace hydroservo::python
