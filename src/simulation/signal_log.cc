#include "simulation/signal_log.h"

#include <stdexcept>

#include <fmt/format.h>
#include <fmt/ranges.h>

namespace hydroservo {

SignalLog::SignalLog(std::vector<std::string> names)
    : names_(std::move(names)), columns_(names_.size()) {}

void SignalLog::reserve(std::size_t rows) {
  for (auto& c : columns_) c.reserve(rows);
}

void SignalLog::Append(std::span<const double> row) {
  for (std::size_t i = 0; i < columns_.size(); ++i) columns_[i].push_back(row[i]);
}

int SignalLog::Index(std::string_view name) const {
  for (std::size_t i = 0; i < names_.size(); ++i)
    if (names_[i] == name) return static_cast<int>(i);
  return -1;
}

std::span<const double> SignalLog::Column(std::string_view name) const {
  const int i = Index(name);
  if (i < 0)
    throw std::out_of_range(
        fmt::format("the run has no signal {}; it has {}", name, fmt::join(names_, ", ")));
  return Column(i);
}

}  // namespace hydroservo
