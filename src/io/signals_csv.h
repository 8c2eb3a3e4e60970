#pragma once

#include <span>
#include <string>
#include <vector>

#include "simulation/signal_log.h"

namespace hydroservo {

/// The signals as CSV: a header of named, unit-suffixed columns, one row per output time, numbers
/// in their shortest exact form (so the same run gives the same bytes), NaN where a signal does
/// not apply (the reference in open loop).
std::string SignalsToCsv(const SignalLog& signals);

/// signals.csv's first line: the names, comma-separated, and a newline.
std::string SignalsCsvHeader(const std::vector<std::string>& names);

/// Appends one row of signals.csv to `out`, as SignalsToCsv writes it: the row streamed to disk
/// (io/streamed_run.h) and the one of a whole log are the same bytes. `time_column`: the index of
/// t_s in the row (-1: none).
void AppendSignalsCsvRow(std::string& out, std::span<const double> row, int time_column);

}  // namespace hydroservo
