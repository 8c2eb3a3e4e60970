// identify: a continuous transfer function fitted to records given as numpy arrays or CSV files,
// the fit run without the GIL.

#include <fmt/format.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "bindings.h"
#include "convert.h"
#include "identification/identify.h"
#include "identification/model_checks.h"
#include "identification/order_selection.h"
#include "io/echo.h"
#include "io/record_csv.h"

namespace hydroservo::python {
namespace {

// The checks the CSV reader makes, with the array's name and index where it names file and line.
IoRecord ArraysToRecord(const std::string& name, const py::handle& t, const py::handle& u,
                        const py::handle& y, std::size_t min_samples) {
  IoRecord r{name, FiniteVector(t, name + " t_s"), FiniteVector(u, name + " u"),
             FiniteVector(y, name + " y")};
  if (r.u.size() != r.t_s.size() || r.y.size() != r.t_s.size())
    throw py::value_error(
        fmt::format("{}: t_s, u and y must have the same length; they have {}, {} and {} samples",
                    name, r.t_s.size(), r.u.size(), r.y.size()));
  for (std::size_t i = 1; i < r.t_s.size(); ++i)
    if (!(r.t_s[i] > r.t_s[i - 1]))
      throw py::value_error(fmt::format("{}: t_s[{}] = {} does not increase (previous {})", name, i,
                                        r.t_s[i], r.t_s[i - 1]));
  if (r.t_s.size() < min_samples)
    throw py::value_error(
        fmt::format("{}: {} samples; this fit needs at least {}", name, r.t_s.size(), min_samples));
  return r;
}

py::dict ReportDict(const RecordReport& r) {
  py::dict d;
  d["fit_percent"] = r.fit_percent;
  d["removed_input_offset"] = r.removed.input_offset;
  d["removed_output_offset"] = r.removed.output_offset;
  d["removed_output_slope_per_s"] = r.removed.output_slope_per_s;
  d["estimated_input_offset"] = r.start.input_offset;
  d["estimated_initial_output"] = r.start.initial_output;
  const Linearity& lin = r.linearity;
  d["distortion_percent"] =
      lin.defined ? py::object(py::float_(lin.distortion_percent)) : py::none();
  d["noise_percent"] = lin.defined && std::isfinite(lin.noise_percent)
                           ? py::object(py::float_(lin.noise_percent))
                           : py::none();
  return d;
}

py::list SelectionList(const OrderSelection& selection) {
  py::list out;
  for (std::size_t i = 0; i < selection.candidates.size(); ++i) {
    const OrderCandidate& c = selection.candidates[i];
    py::dict d;
    d["poles"] = c.structure.den_order;
    d["zeros"] = c.structure.num_order;
    d["fit_percent"] = c.fit_percent;
    d["validation_fit_percent"] =
        c.validation_fit_percent ? py::object(py::float_(*c.validation_fit_percent)) : py::none();
    d["aic"] = c.aic;
    d["recommended"] = i == selection.recommended;
    out.append(d);
  }
  return out;
}

// The order range as the CLI's --order LOW:HIGH: each order fitted, the lowest AIC kept.
struct OrderRange {
  int low, high;
};

py::dict Run(const std::vector<IoRecord>& records, const std::optional<IoRecord>& validation,
             const IdentifyOptions& options, const OrderRange& orders) {
  std::optional<OrderSelection> selection;
  std::optional<RecordReport> validation_report;
  std::vector<std::string> warnings;
  TransferFunction model{Polynomial({0.0}), Polynomial({1.0})};
  {
    py::gil_scoped_release release;
    selection = SelectOrderByAic(records, validation, options, orders.low, orders.high);
    const IdentifyResult& result = selection->result;
    model = result.model.Normalized();
    if (validation) validation_report = ValidateOn(model, *validation, selection->options);
    warnings = result.warnings;
    for (std::string& w :
         CheckModel(model, selection->options.structure, result.mean_fit_percent(),
                    validation_report ? std::optional<double>(validation_report->fit_percent)
                                      : std::nullopt))
      warnings.push_back(std::move(w));
  }
  const IdentifyResult& result = selection->result;
  py::dict d;
  d["num"] = ToArray(model.num().coefficients());
  d["den"] = ToArray(model.den().coefficients());
  d["poles"] = ToComplexArray(model.Poles());
  d["order"] = selection->options.structure.den_order;
  d["zeros"] = selection->options.structure.num_order;
  d["fit_percent"] = result.mean_fit_percent();
  py::list records_out;
  for (const RecordReport& r : result.records) records_out.append(ReportDict(r));
  d["records"] = records_out;
  d["validation"] = validation_report ? py::object(ReportDict(*validation_report)) : py::none();
  d["order_selection"] = SelectionList(*selection);
  const TransferFunction start = result.output_error_start.Normalized();
  d["frequency_fit_num"] = ToArray(start.num().coefficients());
  d["frequency_fit_den"] = ToArray(start.den().coefficients());
  d["reflected_start_poles"] = result.reflected_start_poles;
  d["output_error_iterations"] = result.output_error_iterations;
  d["output_error_status"] = ToString(result.output_error_status);
  d["decimation"] = result.decimation;  // fitted on every decimation-th sample (long records)
  for (std::string& w : warnings) w = KeywordSpelling(w);
  d["warnings"] = warnings;
  return d;
}

IdentifyOptions Options(const OrderRange& orders, int zeros, bool integrator,
                        std::optional<double> skip_s, const std::string& detrend) {
  // In this front end's own names: the library's message cannot know them.
  const std::string given = orders.low == orders.high
                                ? fmt::format("order={}", orders.low)
                                : fmt::format("order=({}, {})", orders.low, orders.high);
  for (const int order : {orders.low, orders.high})
    if (order < 1 || order > kMaxDenominatorOrder)
      throw std::invalid_argument(
          fmt::format("{} must be in [1, {}]", given, kMaxDenominatorOrder));
  if (orders.low > orders.high)
    throw std::invalid_argument(fmt::format("{}: low must not exceed high", given));
  if (zeros < 0 || zeros > orders.high - 1)
    throw std::invalid_argument(fmt::format(
        "zeros={} must be in [0, {}]: fewer zeros than poles ({})", zeros, orders.high - 1, given));
  IdentifyOptions o{ModelStructure{orders.high, zeros, integrator}, skip_s,
                    ParseDetrendMode(detrend)};
  o.Validate();
  // Ctrl-C stops a fit between two of its evaluations (the fit runs without the GIL).
  o.poll = [] {
    py::gil_scoped_acquire acquire;
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
  };
  return o;
}

// A record given as (t_s, u, y): any other object is named, not cast ("Unable to cast").
py::sequence RecordTriple(const py::handle& record, const std::string& name) {
  if ((!py::isinstance<py::tuple>(record) && !py::isinstance<py::list>(record)) ||
      py::len(record) != 3)
    throw py::type_error(fmt::format("{}: expected a (t_s, u, y) tuple of arrays, got {}", name,
                                     CutEcho(py::repr(record).cast<std::string>())));
  return py::reinterpret_borrow<py::sequence>(record);
}

py::dict IdentifyArrays(const py::list& records, const py::object& validation, int order_low,
                        int order_high, int zeros, bool integrator, std::optional<double> skip_s,
                        const std::string& detrend) {
  const OrderRange orders{order_low, order_high};
  const IdentifyOptions o = Options(orders, zeros, integrator, skip_s, detrend);
  const std::size_t min_samples = 10 * static_cast<std::size_t>(o.structure.parameters());
  std::vector<IoRecord> rs;
  for (std::size_t i = 0; i < records.size(); ++i) {
    const std::string name = fmt::format("record {}", i);
    const py::sequence tuy = RecordTriple(records[i], name);
    rs.push_back(ArraysToRecord(name, tuy[0], tuy[1], tuy[2], min_samples));
  }
  std::optional<IoRecord> v;
  if (!validation.is_none()) {
    const py::sequence tuy = RecordTriple(validation, "validation");
    v = ArraysToRecord("validation", tuy[0], tuy[1], tuy[2], min_samples);
  }
  return Run(rs, v, o, orders);
}

py::dict IdentifyFiles(const std::vector<std::filesystem::path>& files,
                       const std::optional<std::filesystem::path>& validation, int order_low,
                       int order_high, int zeros, bool integrator, std::optional<double> skip_s,
                       const std::string& detrend, const std::string& time,
                       const std::string& input, const std::string& output,
                       const std::optional<std::string>& time_unit) {
  if (files.empty()) throw py::value_error("identify_files: no record files; give one or more");
  const OrderRange orders{order_low, order_high};
  const IdentifyOptions o = Options(orders, zeros, integrator, skip_s, detrend);
  RecordColumns columns{time, input, output, std::nullopt};
  if (time_unit) columns.time_unit = ParseTimeUnit(*time_unit);
  const std::size_t min_samples = 10 * static_cast<std::size_t>(o.structure.parameters());
  const auto read = [&](const std::filesystem::path& p) {
    if (!std::filesystem::exists(p)) {
      PyErr_SetObject(PyExc_FileNotFoundError,
                      py::make_tuple(ENOENT, "no such record file", py::str(p.string())).ptr());
      throw py::error_already_set();
    }
    return ReadRecord(p.string(), columns, min_samples).record;
  };
  std::vector<IoRecord> rs;
  for (const auto& f : files) rs.push_back(read(f));
  std::optional<IoRecord> v;
  if (validation) v = read(*validation);
  return Run(rs, v, o, orders);
}

}  // namespace

void BindIdentify(py::module_& m) {
  m.def("_identify_arrays", &IdentifyArrays, py::arg("records"), py::arg("validation"),
        py::arg("order_low"), py::arg("order_high"), py::arg("zeros"), py::arg("integrator"),
        py::arg("skip_s"), py::arg("detrend"));
  m.def("_identify_files", &IdentifyFiles, py::arg("files"), py::arg("validation"),
        py::arg("order_low"), py::arg("order_high"), py::arg("zeros"), py::arg("integrator"),
        py::arg("skip_s"), py::arg("detrend"), py::arg("time"), py::arg("input"), py::arg("output"),
        py::arg("time_unit"));
}

}  // namespace hydroservo::python
