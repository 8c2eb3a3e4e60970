#include "io/signals_csv.h"

#include <cmath>
#include <iterator>

#include <fmt/format.h>

namespace hydroservo {
namespace {

void Put(std::string& out, double v, char end) {
  if (std::isnan(v)) {
    out += "NaN";
  } else {
    fmt::format_to(std::back_inserter(out), "{}", v);
  }
  out += end;
}

}  // namespace

std::string SignalsToCsv(const SignalLog& signals) {
  std::string out;
  const std::size_t columns = signals.names().size();
  for (std::size_t j = 0; j < columns; ++j) {
    out += signals.names()[j];
    out += j + 1 == columns ? '\n' : ',';
  }
  out.reserve(out.size() + signals.size() * 20 * columns);
  for (std::size_t i = 0; i < signals.size(); ++i)
    for (std::size_t j = 0; j < columns; ++j)
      Put(out, signals.Column(static_cast<int>(j))[i], j + 1 == columns ? '\n' : ',');
  return out;
}

}  // namespace hydroservo
