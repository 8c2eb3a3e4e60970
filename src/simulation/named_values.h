#pragma once
// Values keyed by a state's name (initial states, absolute tolerances): the states differ from
// plant to plant, so a scenario names them.

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace hydroservo {

struct NamedValues {
  std::vector<std::pair<std::string, double>> entries;

  /// Sets or replaces the value of `name`.
  void Set(std::string_view name, double value) {
    for (auto& [n, v] : entries)
      if (n == name) {
        v = value;
        return;
      }
    entries.emplace_back(std::string(name), value);
  }
  std::optional<double> Find(std::string_view name) const {
    for (const auto& [n, v] : entries)
      if (n == name) return v;
    return std::nullopt;
  }
};

}  // namespace hydroservo
