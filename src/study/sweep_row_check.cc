#include "study/sweep_row_check.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <stdexcept>

#include <fmt/format.h>

#include "io/number_text.h"

namespace hydroservo {
namespace {

// sweep.csv's text columns (study/sweep.h SweepHeader); every other column holds numbers.
constexpr std::array<std::string_view, 5> kTextColumns{"solver", "verdict", "press_verdict", "stop",
                                                       "error"};

bool WholeNumber(std::string_view s, long& value) {
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  return !s.empty() && ec == std::errc() && end == s.data() + s.size() && value >= 0;
}

// A field as the message shows it: a damaged row can hold anything, of any length.
std::string Shown(std::string_view s) {
  constexpr std::size_t kShown = 40;
  return s.size() <= kShown ? std::string(s) : std::string(s.substr(0, kShown)) + "...";
}

}  // namespace

std::vector<std::string> SweepFields(std::string_view line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
      fields.back() += '"';
      ++i;
    } else if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      fields.emplace_back();
    } else {
      fields.back() += c;
    }
  }
  if (quoted) throw std::invalid_argument("a quoted field is not closed");
  return fields;
}

long CheckSweepRow(const std::vector<std::string>& header, std::string_view line) {
  const std::vector<std::string> fields = SweepFields(line);
  if (fields.size() != header.size())
    throw std::invalid_argument(
        fmt::format("{} of the header's {} fields", fields.size(), header.size()));
  long run = -1;
  if (!WholeNumber(fields[0], run))
    throw std::invalid_argument(
        fmt::format("run \"{}\" is not a whole number >= 0", Shown(fields[0])));
  double number = 0.0;
  for (std::size_t k = 1; k < fields.size(); ++k) {
    const std::string& column = header[k];
    if (std::find(kTextColumns.begin(), kTextColumns.end(), column) != kTextColumns.end()) continue;
    long count = 0;
    if (column == "steps" || column == "rhs_evaluations") {
      if (!WholeNumber(fields[k], count))
        throw std::invalid_argument(
            fmt::format("{} \"{}\" is not a whole number >= 0", column, Shown(fields[k])));
    } else if (!fields[k].empty() && !ParseFiniteNumber(fields[k], number)) {
      throw std::invalid_argument(
          fmt::format("{} \"{}\" is neither empty nor a finite number", column, Shown(fields[k])));
    }
  }
  return run;
}

}  // namespace hydroservo
