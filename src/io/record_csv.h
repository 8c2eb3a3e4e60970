#pragma once
// An identification record read from a CSV file: hydroservo's signals.csv or a rig's own log.

#include <optional>
#include <string>

#include "identification/record.h"
#include "io/csv_table.h"
#include "model/signal_names.h"

namespace hydroservo {

enum class TimeUnit { kSeconds, kMilliseconds };

/// Which columns hold the record, named as the CSV header writes them (or without their unit).
struct RecordColumns {
  std::string time = signal_name::kTimeS;
  std::string input = signal_name::kCommandV;
  std::string output = signal_name::kPositionM;
  /// Unset: the unit the time column's header states ("[ms]", "(s)", a "_ms" or "_s" suffix),
  /// seconds when it states none.
  std::optional<TimeUnit> time_unit;
};

/// "s" or "ms" to a unit.
/// @throws std::invalid_argument naming --time-unit and the allowed values.
TimeUnit ParseTimeUnit(const std::string& text);

struct RecordFile {
  IoRecord record;  ///< time in seconds
  /// How the file was read, when a reader could not have told from the file alone: the separator
  /// of an ambiguous header, a time unit assumed. Empty otherwise.
  std::string notes;
};

/// Reads the time, input and output columns of a CSV file.
/// @throws CsvError naming the file, line and column for a missing column, a value that is not a
///         finite number, a time that does not increase, a --time-unit that contradicts the header,
///         or fewer than min_samples rows.
RecordFile ReadRecord(const std::string& path, const RecordColumns& columns,
                      std::size_t min_samples);

/// The record in a table already read (ReadCsv, ParseCsv).
/// @throws CsvError as ReadRecord.
RecordFile RecordFromTable(const CsvTable& table, const RecordColumns& columns,
                           std::size_t min_samples);

}  // namespace hydroservo
