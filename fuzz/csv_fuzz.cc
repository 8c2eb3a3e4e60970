// libFuzzer harness: any text given to the CSV reader (hydroservo's signals.csv, a rig's log)
// either becomes a table and a record that keep their promises or a CsvError; anything else (a
// crash, another exception, a sanitizer report) is a defect.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "io/csv_table.h"
#include "io/record_csv.h"

namespace {

void Demand(bool condition) {
  if (!condition) std::abort();
}

// Every column the header names either reads as finite numbers, one per row, or is refused.
void CheckColumns(const hydroservo::CsvTable& t) {
  Demand(t.fields.size() == t.names.size());
  for (const auto& column : t.fields) Demand(column.size() == t.row_lines.size());
  for (const std::string& name : t.names) {
    try {
      for (double v : t.Column(name)) Demand(std::isfinite(v));
    } catch (const hydroservo::CsvError&) {
    }
  }
}

// A record that reads has finite, strictly increasing times and as many samples of each signal.
void CheckRecord(const hydroservo::CsvTable& t, const hydroservo::RecordColumns& columns) {
  try {
    const hydroservo::IoRecord r = hydroservo::RecordFromTable(t, columns, 2).record;
    Demand(r.t_s.size() >= 2 && r.u.size() == r.t_s.size() && r.y.size() == r.t_s.size());
    for (std::size_t i = 0; i < r.t_s.size(); ++i) {
      Demand(std::isfinite(r.t_s[i]) && std::isfinite(r.u[i]) && std::isfinite(r.y[i]));
      if (i > 0) Demand(r.t_s[i] > r.t_s[i - 1]);
    }
  } catch (const hydroservo::CsvError&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const hydroservo::CsvTable t = hydroservo::ParseCsv(text, "fuzz.csv");
    CheckColumns(t);
    CheckRecord(t, {});  // signals.csv's columns
    if (t.names.size() >= 3) {
      // A rig's log: its own first three columns, the time unit from the header or in ms.
      hydroservo::RecordColumns rig{t.names[0], t.names[1], t.names[2], std::nullopt};
      CheckRecord(t, rig);
      rig.time_unit = hydroservo::TimeUnit::kMilliseconds;
      CheckRecord(t, rig);
    }
  } catch (const hydroservo::CsvError&) {
  }
  return 0;
}
