#include "io/signals_csv.h"

#include <cmath>
#include <iterator>

#include <fmt/format.h>

#include "model/signal_names.h"

namespace hydroservo {
namespace {

void Put(std::string& out, double v, char end) {
  if (std::isnan(v)) {
    out += "NaN";
  } else if (std::fpclassify(v) == FP_SUBNORMAL) {
    // A decaying signal (the spool's velocity at rest) reaches 1e-308 only as round-off, far
    // below any state's absolute tolerance (the smallest default is 2.4e-10 m): it is 0 to the
    // tolerance, and readers that flush or refuse subnormals then read what was meant.
    out += '0';
  } else {
    fmt::format_to(std::back_inserter(out), "{}", v);
  }
  out += end;
}

}  // namespace

std::string SignalsCsvHeader(const std::vector<std::string>& names) {
  std::string out;
  for (std::size_t j = 0; j < names.size(); ++j) {
    out += names[j];
    out += j + 1 == names.size() ? '\n' : ',';
  }
  return out;
}

void AppendSignalsCsvRow(std::string& out, std::span<const double> row, int time_column) {
  for (std::size_t j = 0; j < row.size(); ++j) {
    const double v = row[j];
    const char end = j + 1 == row.size() ? '\n' : ',';
    // A time on the output grid, k * step, is a decimal one rounding off it: 938 x 0.001 is
    // 0.9380000000000001 in binary. 15 digits print the grid's decimal (0.938) and keep every
    // step down to 1e-9 s over runs shorter than 1e6 s.
    if (static_cast<int>(j) == time_column && std::isfinite(v)) {
      fmt::format_to(std::back_inserter(out), "{:.15g}{}", v, end);
    } else {
      Put(out, v, end);
    }
  }
}

std::string SignalsToCsv(const SignalLog& signals) {
  std::string out = SignalsCsvHeader(signals.names());
  const std::size_t columns = signals.names().size();
  const int time_column = signals.Index(signal_name::kTimeS);
  out.reserve(out.size() + signals.size() * 20 * columns);
  std::vector<double> row(columns);
  for (std::size_t i = 0; i < signals.size(); ++i) {
    for (std::size_t j = 0; j < columns; ++j) row[j] = signals.Column(static_cast<int>(j))[i];
    AppendSignalsCsvRow(out, row, time_column);
  }
  return out;
}

}  // namespace hydroservo
