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
#include "simulation/controller_descriptors.h"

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
  toml::table table = OverrideTable(base.table, v);
  Scenario s = OverrideScenario(table, base.file, {});
  return {std::move(table), base.file, std::move(s)};
}

// ControllerKinds() as dicts: the table the scenario reader checks [controller] against.
py::list ControllerKindList() {
  py::list kinds;
  for (const ControllerKindInfo& k : ControllerKinds()) {
    py::list keys;
    for (const ControllerKeyDoc& key : k.keys) {
      py::dict d;
      d["key"] = key.key;
      d["unit"] = key.unit;
      d["rule"] = key.rule;
      d["default"] = key.default_value;
      d["description"] = key.description;
      keys.append(d);
    }
    py::dict d;
    d["name"] = k.name;
    d["description"] = k.description;
    d["keys"] = keys;
    kinds.append(d);
  }
  return kinds;
}

std::string ToToml(const PyScenario& s) {
  std::ostringstream text;
  text << s.table;
  return text.str();
}

}  // namespace

void BindScenario(py::module_& m) {
  m.def("_controller_kinds", &ControllerKindList);
  py::class_<PyScenario>(m, "Scenario",
                         "One run's description: plant, sensor, controller, reference, solver. A "
                         "value: with_overrides returns a changed copy.")
      .def(py::init([] {
             return PyScenario{{}, "<default>", DefaultScenario()};
           }),
           "The built-in default: the paper's closed loop (microcontroller PD, Kp 1000 V/m, Kd "
           "7.4 V s/m at 1 kHz, 39 mm step, 1 s), as `hydroservo simulate` without a file.")
      .def_static("load", &Load, py::arg("path"),
                  "Reads a scenario file (TOML). Raises FileNotFoundError for a missing file, "
                  "ValueError with the CLI's message (FILE:LINE:COLUMN, the key and its rule).")
      .def_static("from_dict", &FromDict, py::arg("d"),
                  "A scenario from a dict of the file's tables ({'plant': {'mass_kg': 20}}), "
                  "rendered to TOML and read by the same reader: ValueError naming the key, "
                  "TypeError for a value TOML cannot hold.")
      .def("with_overrides", &WithOverrides, py::arg("values"),
           "A copy with dotted keys set to numbers ({'plant.mass_kg': 20}), checked as "
           "`hydroservo sweep --vary` checks them; ValueError naming the key.")
      .def(
          "to_dict", [](const PyScenario& s) { return TomlToDict(s.table); },
          "The keys the file, the dict or the overrides set, as a dict; absent keys take the "
          "built-in defaults (params() lists every plant parameter). from_dict(to_dict()) gives "
          "the same scenario.")
      .def("to_toml", &ToToml, "to_dict() as scenario-file text.")
      .def_property_readonly("file", [](const PyScenario& s) { return s.file; })
      .def_property_readonly("duration_s",
                             [](const PyScenario& s) { return s.scenario.duration_s; })
      .def_property_readonly("output_step_s",
                             [](const PyScenario& s) { return s.scenario.output_step_s; })
      .def_property_readonly(
          "plant_kind",
          [](const PyScenario& s) { return std::string(PlantKindName(s.scenario.plant)); })
      .def("__repr__", [](const PyScenario& s) {
        return fmt::format("<hydroservo.Scenario {} ({} tables set)>", s.file, s.table.size());
      });
}

}  // namespace hydroservo::python
