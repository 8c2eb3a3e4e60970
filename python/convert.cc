#include "convert.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <string_view>
#include <utility>

#include <fmt/format.h>
#include <pybind11/stl.h>

#include "io/echo.h"
#include "io/toml_nesting.h"

namespace hydroservo::python {

namespace {

// The library's option errors name the command line's flags (--spread, --freqs-hz); from Python
// the same option is a keyword argument (spread, frequencies_hz). Only flags with a keyword are
// respelled, whole; the others are left as they are.
constexpr std::array<std::pair<std::string_view, std::string_view>, 20> kKeywordOfFlag{{
    {"--amplitude", "amplitude_v"},
    {"--controller", "controller"},
    {"--controllers", "controllers"},
    {"--detrend", "detrend"},
    {"--duration-s", "chirp_duration_s"},
    {"--freqs-hz", "frequencies_hz"},
    {"--hold-kp", "hold_kp_v_per_m"},
    {"--jobs", "jobs"},
    {"--loop", "loop"},
    {"--max-evaluations", "max_evaluations"},
    {"--min-gain-margin-db", "min_gain_margin_db"},
    {"--min-phase-margin-deg", "min_phase_margin_deg"},
    {"--monte-carlo", "monte_carlo"},
    {"--periods", "periods"},
    {"--settle-s", "settle_s"},
    {"--skip-s", "skip_s"},
    {"--spread", "spread"},
    {"--time-unit", "time_unit"},
    {"--validate", "validation"},
    {"--vary", "vary"},
}};

}  // namespace

std::string KeywordSpelling(const std::string& message) {
  const auto in_flag = [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-';
  };
  std::string out;
  for (std::size_t i = 0; i < message.size();) {
    std::size_t end = i;
    if (message.compare(i, 2, "--") == 0)
      for (end = i + 2; end < message.size() && in_flag(message[end]);) ++end;
    const std::string_view flag = std::string_view(message).substr(i, end - i);
    const auto known = std::find_if(kKeywordOfFlag.begin(), kKeywordOfFlag.end(),
                                    [&](const auto& f) { return f.first == flag; });
    if (end > i && known != kKeywordOfFlag.end()) {
      out += known->second;
      i = end;
    } else {
      out += message[i++];
    }
  }
  return out;
}

namespace {

std::string Join(const std::string& prefix, const std::string& key) {
  return prefix.empty() ? key : prefix + "." + key;
}

void AppendValue(toml::array& a, const py::handle& v, const std::string& key, int depth);
toml::table DictToTomlAt(const py::dict& d, const std::string& prefix, int depth);

// bool before int: Python's True is an int too. `depth` counts the dicts and lists around v: a
// dict that holds itself, or one nested 20,000 deep, stops at the bound a scenario file has.
template <typename Insert>
void InsertValue(const py::handle& v, const std::string& key, int depth, Insert insert) {
  const bool container =
      py::isinstance<py::dict>(v) || py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v);
  if (container && depth >= kMaxTomlNesting)
    throw py::value_error(fmt::format(
        "{}: dicts and lists nest more than {} deep (does one contain itself?); a scenario "
        "nests a few levels",
        CutEcho(key), kMaxTomlNesting));
  if (py::isinstance<py::bool_>(v)) {
    insert(v.cast<bool>());
  } else if (py::isinstance<py::int_>(v) || py::hasattr(v, "__index__")) {
    const py::int_ i(py::reinterpret_borrow<py::object>(v));
    // pybind's own error is "Unable to cast Python instance to C++ type".
    std::int64_t value = 0;
    try {
      value = i.cast<std::int64_t>();
    } catch (const py::cast_error&) {
      throw py::value_error(fmt::format(
          "{} = {}: an integer beyond 64 bits, which a scenario cannot hold (write it as a float)",
          CutEcho(key), CutEcho(py::repr(i).cast<std::string>())));
    }
    insert(value);
  } else if (py::isinstance<py::float_>(v) || py::hasattr(v, "__float__")) {
    insert(py::float_(py::reinterpret_borrow<py::object>(v)).cast<double>());
  } else if (py::isinstance<py::str>(v)) {
    insert(v.cast<std::string>());
  } else if (py::isinstance<py::dict>(v)) {
    insert(DictToTomlAt(v.cast<py::dict>(), key, depth + 1));
  } else if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
    toml::array a;
    std::size_t i = 0;
    for (const py::handle item : v)
      AppendValue(a, item, fmt::format("{}[{}]", key, i++), depth + 1);
    insert(std::move(a));
  } else {
    throw py::type_error(fmt::format(
        "{}: a {} is not a scenario value (bool, int, float, str, list or dict)", CutEcho(key),
        py::str(py::type::handle_of(v).attr("__name__")).cast<std::string>()));
  }
}

// Not a template: the array branch of InsertValue recurses through it with one lambda type.
void AppendValue(toml::array& a, const py::handle& v, const std::string& key, int depth) {
  InsertValue(v, key, depth, [&a](auto&& x) { a.push_back(std::forward<decltype(x)>(x)); });
}

toml::table DictToTomlAt(const py::dict& d, const std::string& prefix, int depth) {
  toml::table t;
  for (const auto& [k, v] : d) {
    if (!py::isinstance<py::str>(k))
      throw py::type_error(fmt::format("{}: keys must be str, not {}",
                                       prefix.empty() ? "dict" : CutEcho(prefix),
                                       CutEcho(py::repr(k).cast<std::string>())));
    const std::string key = k.cast<std::string>();
    InsertValue(v, Join(prefix, key), depth,
                [&t, &key](auto&& x) { t.insert_or_assign(key, std::forward<decltype(x)>(x)); });
  }
  return t;
}

py::object NodeToPython(const toml::node& n) {
  if (const auto* t = n.as_table()) return TomlToDict(*t);
  if (const auto* a = n.as_array()) {
    py::list l;
    for (const toml::node& item : *a) l.append(NodeToPython(item));
    return l;
  }
  if (const auto v = n.value_exact<bool>()) return py::bool_(*v);
  if (const auto v = n.value_exact<std::int64_t>()) return py::int_(*v);
  if (const auto v = n.value_exact<double>()) return py::float_(*v);
  if (const auto v = n.value_exact<std::string>()) return py::str(*v);
  std::ostringstream text;  // dates and times: as TOML writes them
  n.visit([&text](const auto& x) { text << x; });
  return py::str(text.str());
}

}  // namespace

toml::table DictToToml(const py::dict& d, const std::string& prefix) {
  return DictToTomlAt(d, prefix, 0);
}

py::dict TomlToDict(const toml::table& t) {
  py::dict d;
  for (const auto& [k, v] : t) d[py::str(std::string(k.str()))] = NodeToPython(v);
  return d;
}

py::object JsonToPython(const nlohmann::ordered_json& j) {
  switch (j.type()) {
    case nlohmann::ordered_json::value_t::object: {
      py::dict d;
      for (const auto& [k, v] : j.items()) d[py::str(k)] = JsonToPython(v);
      return d;
    }
    case nlohmann::ordered_json::value_t::array: {
      py::list l;
      for (const auto& v : j) l.append(JsonToPython(v));
      return l;
    }
    case nlohmann::ordered_json::value_t::boolean:
      return py::bool_(j.get<bool>());
    case nlohmann::ordered_json::value_t::number_integer:
      return py::int_(j.get<std::int64_t>());
    case nlohmann::ordered_json::value_t::number_unsigned:
      return py::int_(j.get<std::uint64_t>());
    case nlohmann::ordered_json::value_t::number_float:
      return py::float_(j.get<double>());
    case nlohmann::ordered_json::value_t::string:
      return py::str(j.get<std::string>());
    default:
      return py::none();
  }
}

py::array_t<double> ToArray(std::span<const double> values) {
  py::array_t<double> a(static_cast<py::ssize_t>(values.size()));
  std::copy(values.begin(), values.end(), a.mutable_data());
  return a;
}

py::array_t<std::complex<double>> ToComplexArray(const std::vector<std::complex<double>>& values) {
  py::array_t<std::complex<double>> a(static_cast<py::ssize_t>(values.size()));
  std::copy(values.begin(), values.end(), a.mutable_data());
  return a;
}

std::vector<double> FiniteVector(const py::handle& values, const std::string& what) {
  // ensure() clears the Python error of a value numpy cannot convert and returns null.
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(values);
  if (!a) throw py::type_error(fmt::format("{}: expected a sequence of numbers", what));
  if (a.ndim() != 1)
    throw py::value_error(
        fmt::format("{}: expected a one-dimensional array, got {} dimensions", what, a.ndim()));
  if (a.size() == 0) throw py::value_error(fmt::format("{}: is empty", what));
  std::vector<double> v(a.data(), a.data() + a.size());
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i]))
      throw py::value_error(
          fmt::format("{}[{}] = {}: every value must be a finite number", what, i, v[i]));
  return v;
}

}  // namespace hydroservo::python
