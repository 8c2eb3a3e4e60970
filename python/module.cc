// hydroservo._core: the library for Python. Errors become Python's: a bad value (the reader's
// message, naming file, key and rule) a ValueError, a run that cannot go on a RuntimeError.

#include <stdexcept>
#include <string>

#include <pybind11/pybind11.h>

#include "bindings.h"
#include "io/csv_table.h"
#include "io/toml_reader.h"

namespace py = pybind11;

namespace {

// The library's option errors name the command line's flags (--spread, --max-evaluations); from
// Python the same option is the keyword argument spelled with underscores (spread,
// max_evaluations).
std::string KeywordSpelling(const std::string& message) {
  const auto lower = [](char c) { return c >= 'a' && c <= 'z'; };
  const auto digit = [](char c) { return c >= '0' && c <= '9'; };
  std::string out;
  for (std::size_t i = 0; i < message.size();) {
    if (message.compare(i, 2, "--") != 0 || i + 2 >= message.size() || !lower(message[i + 2])) {
      out += message[i++];
      continue;
    }
    for (i += 2; i < message.size() &&
                 (lower(message[i]) || digit(message[i]) ||
                  (message[i] == '-' && i + 1 < message.size() && lower(message[i + 1])));
         ++i)
      out += message[i] == '-' ? '_' : message[i];
  }
  return out;
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "hydroservo's C++ library (see the package hydroservo for the documented API)";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const hydroservo::ScenarioError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const hydroservo::CsvError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const std::invalid_argument& e) {
      PyErr_SetString(PyExc_ValueError, KeywordSpelling(e.what()).c_str());
    }
  });
  hydroservo::python::BindScenario(m);
  hydroservo::python::BindSimulate(m);
  hydroservo::python::BindLinear(m);
  hydroservo::python::BindIdentify(m);
  hydroservo::python::BindSweep(m);
}
