#pragma once
// Conversions between Python objects and the library's values: TOML tables and dicts, JSON and
// Python objects, numpy arrays and vectors.

#include <span>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <toml++/toml.h>
#include <nlohmann/json.hpp>

namespace hydroservo::python {

namespace py = pybind11;

/// A dict of str keys and bool, int, float, str, list or dict values as a TOML table.
/// @throws py::type_error naming the dotted key of a value TOML cannot hold.
toml::table DictToToml(const py::dict& d, const std::string& prefix = "");
py::dict TomlToDict(const toml::table& t);

/// JSON as the objects json.loads makes (dict, list, float, int, str, bool, None).
py::object JsonToPython(const nlohmann::ordered_json& j);

py::array_t<double> ToArray(std::span<const double> values);
/// complex numpy array of roots
py::array_t<std::complex<double>> ToComplexArray(const std::vector<std::complex<double>>& values);

/// A library message with the command line's flags respelled as the module's keywords
/// (--freqs-hz: frequencies_hz), for the errors and warnings Python shows.
std::string KeywordSpelling(const std::string& message);

/// A one-dimensional sequence of finite numbers.
/// @throws py::value_error naming `what` and the first entry that is not finite, or an empty or
///         multi-dimensional array.
std::vector<double> FiniteVector(const py::handle& values, const std::string& what);

}  // namespace hydroservo::python
