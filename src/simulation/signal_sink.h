#pragma once
// Where a run's rows go as the run makes them (odeint's observer, one row per output instant):
// the result's SignalLog by default, or a caller's sink that writes them to disk and keeps only
// what it needs, so that memory does not grow with the row count.

#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace hydroservo {

class SignalSink {
 public:
  virtual ~SignalSink() = default;
  /// Once, before the first row: the columns (as SignalLog's names) and the rows the output grid
  /// will have (a run that stops has fewer, plus a last row at the stop).
  virtual void Begin(const std::vector<std::string>& names, std::size_t expected_rows) = 0;
  /// One row in Begin's column order, on an increasing time grid. May throw (a full disk): the
  /// run stops with that exception.
  virtual void Append(std::span<const double> row) = 0;
};

}  // namespace hydroservo
