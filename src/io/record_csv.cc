#include "io/record_csv.h"

#include <array>
#include <stdexcept>
#include <string_view>
#include <vector>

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

namespace {

// A CsvTable's rows as a CsvRowReader gives a file's.
class TableRows {
 public:
  explicit TableRows(const CsvTable& t) : t_(t) {}
  const std::string& file() const { return t_.file; }
  const std::vector<std::string>& names() const { return t_.names; }
  char separator() const { return t_.separator; }
  const std::string& separator_note() const { return t_.separator_note; }
  std::size_t rows_at_most() const { return t_.row_lines.size(); }
  bool Next(std::vector<std::string_view>& fields, int& line) {
    if (row_ == t_.row_lines.size()) return false;
    fields.clear();
    for (const auto& column : t_.fields) fields.emplace_back(column[row_]);
    line = t_.row_lines[row_++];
    return true;
  }

 private:
  const CsvTable& t_;
  std::size_t row_ = 0;
};

// The record as the rows stream by, each check made in the order a table read whole makes them:
// a row with the wrong number of fields anywhere first (the source throws it), then for the
// time, input and output column in turn its name and its first field that is not a number, then
// the time unit, a time that does not increase, the count. Only the numbers are kept.
template <class Rows>
RecordFile ReadRows(Rows& rows, const RecordColumns& columns, std::size_t min_samples) {
  const std::string& path = rows.file();
  struct Column {
    std::size_t index = 0;
    std::string error;  // the first, thrown once the whole file is read
    std::vector<double>* values;
  };
  RecordFile file{{path, {}, {}, {}}, rows.separator_note()};
  IoRecord& r = file.record;
  std::array<Column, 3> wanted{Column{0, "", &r.t_s}, Column{0, "", &r.u}, Column{0, "", &r.y}};
  const std::array<const std::string*, 3> names{&columns.time, &columns.input, &columns.output};
  for (std::size_t j = 0; j < wanted.size(); ++j) {
    try {
      wanted[j].index = ColumnIndex(path, rows.names(), *names[j]);
      wanted[j].values->reserve(rows.rows_at_most());
    } catch (const CsvError& e) {
      wanted[j].error = e.what();
    }
  }
  const std::string time_header = wanted[0].error.empty() ? rows.names()[wanted[0].index] : "";
  const std::optional<TimeUnit> stated = StatedUnit(time_header);
  const TimeUnit unit =
      columns.time_unit ? *columns.time_unit : stated.value_or(TimeUnit::kSeconds);
  std::string scratch, previous_time_text, not_increasing;
  std::vector<std::string_view> fields;
  int line = 0;
  while (rows.Next(fields, line)) {
    for (Column& c : wanted) {
      if (!c.error.empty()) continue;
      double v = 0.0;
      if (ParseCsvNumber(fields[c.index], rows.separator(), scratch, v)) {
        c.values->push_back(v);
      } else {
        c.error = NotANumberMessage(path, line, rows.names()[c.index], fields[c.index]);
      }
    }
    if (!wanted[0].error.empty() || !not_increasing.empty()) continue;
    if (unit == TimeUnit::kMilliseconds) r.t_s.back() *= 1e-3;
    const std::string_view time_text = fields[wanted[0].index];
    if (r.t_s.size() > 1 && !(r.t_s.back() > r.t_s[r.t_s.size() - 2]))
      not_increasing = fmt::format("{}:{}: column {}: {} does not increase (previous {})", path,
                                   line, time_header, time_text, previous_time_text);
    previous_time_text.assign(time_text);
  }
  for (const Column& c : wanted)
    if (!c.error.empty()) throw CsvError(c.error);
  if (columns.time_unit && stated && *columns.time_unit != *stated)
    throw CsvError(fmt::format("{}:1: --time-unit {} contradicts the header \"{}\"", path,
                               Name(*columns.time_unit), time_header));
  if (!columns.time_unit && !stated)
    file.notes += fmt::format("{}time column \"{}\" states no unit: read as seconds (--time-unit)",
                              file.notes.empty() ? "" : "; ", time_header);
  if (!not_increasing.empty()) throw CsvError(not_increasing);
  if (r.t_s.size() < min_samples)
    throw CsvError(
        fmt::format("{}: {} samples; this fit needs at least {}", path, r.t_s.size(), min_samples));
  return file;
}

}  // namespace

RecordFile ReadRecord(const std::string& path, const RecordColumns& columns,
                      std::size_t min_samples) {
  CsvRowReader rows(path);
  try {
    return ReadRows(rows, columns, min_samples);
  } catch (const CsvError&) {
    rows.CheckRest();  // an edited record is refused as edited
    throw;
  }
}

RecordFile RecordFromTable(const CsvTable& table, const RecordColumns& columns,
                           std::size_t min_samples) {
  TableRows rows(table);
  return ReadRows(rows, columns, min_samples);
}

}  // namespace hydroservo
