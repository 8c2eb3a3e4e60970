#pragma once
// One input-output record for identification: time, input and output samples.

#include <string>
#include <vector>

#include "simulation/signal_log.h"

namespace hydroservo {

struct IoRecord {
  std::string name;  ///< the file it came from
  std::vector<double> t_s, u, y;
};

/// Reads t_s and the named input and output columns of a CSV file (hydroservo's signals.csv by
/// default: command_v and position_m).
/// @throws CsvError naming the file, line and column for a missing column, a value that is not a
///         finite number, a time that does not increase, or fewer than min_samples rows.
IoRecord ReadRecord(const std::string& path, const std::string& input, const std::string& output,
                    std::size_t min_samples);

/// A record of the command (input) and position (output) of a simulation's signals.
IoRecord RecordFromSignals(const std::string& name, const SignalLog& signals);

/// True when the samples are evenly spaced (to 1e-6 of the step).
bool IsUniform(const IoRecord& r);

}  // namespace hydroservo
