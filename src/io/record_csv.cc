#include "io/record_csv.h"

#include <stdexcept>

#include <fmt/format.h>

#include "io/csv_table.h"

namespace hydroservo {
namespace {

const char* Name(TimeUnit u) { return u == TimeUnit::kSeconds ? "s" : "ms"; }

// The unit the time column's header states, if any.
std::optional<TimeUnit> StatedUnit(const std::string& header) {
  const std::string unit = UnitOf(header);
  if (unit == "s" || (unit.empty() && header.ends_with("_s"))) return TimeUnit::kSeconds;
  if (unit == "ms" || (unit.empty() && header.ends_with("_ms"))) return TimeUnit::kMilliseconds;
  return std::nullopt;
}

}  // namespace

TimeUnit ParseTimeUnit(const std::string& text) {
  if (text == "s") return TimeUnit::kSeconds;
  if (text == "ms") return TimeUnit::kMilliseconds;
  throw std::invalid_argument(fmt::format("--time-unit {}: unknown; allowed: s, ms", text));
}

RecordFile ReadRecord(const std::string& path, const RecordColumns& columns,
                      std::size_t min_samples) {
  return RecordFromTable(ReadCsv(path), columns, min_samples);
}

RecordFile RecordFromTable(const CsvTable& table, const RecordColumns& columns,
                           std::size_t min_samples) {
  const std::string& path = table.file;
  const std::string time_header = table.names[table.Index(columns.time)];
  RecordFile file{
      {path, table.Column(columns.time), table.Column(columns.input), table.Column(columns.output)},
      table.separator_note};
  IoRecord& r = file.record;
  const std::optional<TimeUnit> stated = StatedUnit(time_header);
  if (columns.time_unit && stated && *columns.time_unit != *stated)
    throw CsvError(fmt::format("{}:1: --time-unit {} contradicts the header \"{}\"", path,
                               Name(*columns.time_unit), time_header));
  const TimeUnit unit =
      columns.time_unit ? *columns.time_unit : stated.value_or(TimeUnit::kSeconds);
  if (!columns.time_unit && !stated)
    file.notes += fmt::format("{}time column \"{}\" states no unit: read as seconds (--time-unit)",
                              file.notes.empty() ? "" : "; ", time_header);
  if (unit == TimeUnit::kMilliseconds)
    for (double& t : r.t_s) t *= 1e-3;
  for (std::size_t i = 1; i < r.t_s.size(); ++i)
    if (!(r.t_s[i] > r.t_s[i - 1]))
      throw CsvError(fmt::format("{}:{}: column {}: {} does not increase (previous {})", path,
                                 table.row_lines[i], time_header,
                                 table.fields[table.Index(columns.time)][i],
                                 table.fields[table.Index(columns.time)][i - 1]));
  if (r.t_s.size() < min_samples)
    throw CsvError(
        fmt::format("{}: {} samples; this fit needs at least {}", path, r.t_s.size(), min_samples));
  return file;
}

}  // namespace hydroservo
