// Scenario: load, from_dict, with_overrides, to_dict. Every check is the scenario reader's, so a
// message from Python reads as the CLI's.

#include <filesystem>
#include <sstream>

#include <fmt/format.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "bindings.h"
#include "convert.h"
#include "io/scenario_file.h"
#include "io/scenario_override.h"
#include "py_scenario.h"

namespace hydroservo::python {
namespace {

PyScenario Load(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::string text;
  try {
    text = ReadScenarioText(file);
  } catch (const ScenarioError& e) {
    if (!std::filesystem::exists(path)) {
      PyErr_SetObject(PyExc_FileNotFoundError,
                      py::make_tuple(ENOENT, e.what(), py::str(file)).ptr());
      throw py::error_already_set();
    }
    throw;
  }
  return {ParseToml(text, file), file, ParseScenario(text, file)};
}

// The dict rendered to TOML and read by the scenario reader, as the CLI's sweep does.
PyScenario FromDict(const py::dict& d) {
  const std::string file = "<dict>";
  toml::table table = DictToToml(d);
  Scenario s = OverrideScenario(table, file, {});
  return {std::move(table), file, std::move(s)};
}

PyScenario WithOverrides(const PyScenario& base, const py::dict& values) {
  std::vector<std::pair<std::string, double>> v;
  for (const auto& [k, x] : values) {
    if (!py::isinstance<py::str>(k))
      throw py::type_error(
          fmt::format("with_overrides: keys are dotted scenario keys (str), not {}",
                      py::repr(k).cast<std::string>()));
    const std::string key = k.cast<std::string>();
    if (py::isinstance<py::bool_>(x) || !py::hasattr(x, "__float__"))
      throw py::type_error(fmt::format("with_overrides: {} = {}: the value must be a number", key,
                                       py::repr(x).cast<std::string>()));
    v.emplace_back(key, py::float_(py::reinterpret_borrow<py::object>(x)).cast<double>());
  }
  toml::table table = OverrideTable(base.table, base.file, v);
  Scenario s = OverrideScenario(table, base.file, {});
  return {std::move(table), base.file, std::move(s)};
}

std::string ToToml(const PyScenario& s) {
  std::ostringstream text;
  text << s.table;
  return text.str();
}

}  // namespace

void BindScenario(py::module_& m) {
  py::class_<PyScenario>(m, "Scenario")
      .def(py::init([] {
        return PyScenario{{}, "<default>", DefaultScenario()};
      }))
      .def_static("load", &Load, py::arg("path"))
      .def_static("from_dict", &FromDict, py::arg("d"))
      .def("with_overrides", &WithOverrides, py::arg("values"))
      .def("to_dict", [](const PyScenario& s) { return TomlToDict(s.table); })
      .def("to_toml", &ToToml)
      .def_property_readonly("file", [](const PyScenario& s) { return s.file; })
      .def_property_readonly("duration_s",
                             [](const PyScenario& s) { return s.scenario.duration_s; })
      .def_property_readonly("output_step_s",
                             [](const PyScenario& s) { return s.scenario.output_step_s; })
      .def_property_readonly("plant_kind",
                             [](const PyScenario& s) {
                               return s.scenario.paper_plant() ? "load_pressure" : "two_chamber";
                             })
      .def("__repr__", [](const PyScenario& s) {
        return fmt::format("<hydroservo.Scenario {} ({} keys set)>", s.file, s.table.size());
      });
}

}  // namespace hydroservo::python
