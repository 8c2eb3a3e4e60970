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

std::string SignalsToCsv(const SignalLog& signals) {
  std::string out;
  const std::size_t columns = signals.names().size();
  for (std::size_t j = 0; j < columns; ++j) {
    out += signals.names()[j];
    out += j + 1 == columns ? '\n' : ',';
  }
  out.reserve(out.size() + signals.size() * 20 * columns);
  for (std::size_t i = 0; i < signals.size(); ++i)
    for (std::size_t j = 0; j < columns; ++j) {
      const double v = signals.Column(static_cast<int>(j))[i];
      const char end = j + 1 == columns ? '\n' : ',';
      // A time on the output grid, k * step, is a decimal one rounding off it: 938 x 0.001 is
      // 0.9380000000000001 in binary. 15 digits print the grid's decimal (0.938) and keep
      // every step down to 1e-9 s over runs shorter than 1e6 s.
      if (signals.names()[j] == signal_name::kTimeS && std::isfinite(v)) {
        fmt::format_to(std::back_inserter(out), "{:.15g}{}", v, end);
      } else {
        Put(out, v, end);
      }
    }
  return out;
}

}  // namespace hydroservo
