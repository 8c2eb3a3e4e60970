// hydroservo._core: the library for Python. Errors become Python's: a bad value (the reader's
// message, naming file, key and rule) a ValueError, a run that cannot go on a RuntimeError.

#include <stdexcept>

#include <pybind11/pybind11.h>

#include "bindings.h"
#include "convert.h"
#include "io/csv_table.h"
#include "io/toml_reader.h"

namespace py = pybind11;

PYBIND11_MODULE(_core, m) {
  m.doc() = "hydroservo's C++ library (see the package hydroservo for the documented API)";
  m.attr("__version__") = HYDROSERVO_VERSION;  // the CMake project's, as `hydroservo --version`
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const hydroservo::ScenarioError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const hydroservo::CsvError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const std::invalid_argument& e) {
      PyErr_SetString(PyExc_ValueError, hydroservo::python::KeywordSpelling(e.what()).c_str());
    }
  });
  hydroservo::python::BindScenario(m);
  hydroservo::python::BindSimulate(m);
  hydroservo::python::BindLinear(m);
  hydroservo::python::BindIdentify(m);
  hydroservo::python::BindSweep(m);
}
