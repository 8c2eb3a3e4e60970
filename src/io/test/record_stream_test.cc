// ReadRecord streams the file a line at a time; RecordFromTable reads a table parsed whole
// (ParseCsv), as ReadRecord did before. Both must give the same record, notes and errors, byte
// for byte, on hydroservo's own signals and on hostile text.

#include <cstdio>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "io/csv_table.h"
#include "io/record_csv.h"
#include "io/signals_csv.h"
#include "simulation/simulator.h"

namespace hydroservo {
namespace {

std::string Write(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  FILE* f = std::fopen(path.c_str(), "wb");
  std::fwrite(text.data(), 1, text.size(), f);
  std::fclose(f);
  return path;
}

// The record or the error, as text: two readers agree when these are equal.
std::string Show(const RecordFile& f) {
  std::string out = f.record.name + "|" + f.notes + "|";
  for (const auto* column : {&f.record.t_s, &f.record.u, &f.record.y}) {
    for (double v : *column) out += fmt::format("{} ", v);
    out += "|";
  }
  return out;
}

std::string Streamed(const std::string& path, const RecordColumns& c) {
  try {
    return Show(ReadRecord(path, c, 2));
  } catch (const CsvError& e) {
    return std::string("error: ") + e.what();
  }
}

std::string Whole(const std::string& text, const std::string& path, const RecordColumns& c) {
  try {
    return Show(RecordFromTable(ParseCsv(text, path), c, 2));
  } catch (const CsvError& e) {
    return std::string("error: ") + e.what();
  }
}

// Both readers on `text`, with signals.csv's columns and with a rig's first three, in s and ms.
void ExpectSameRecords(const std::string& name, const std::string& text) {
  const std::string path = Write(name, text);
  std::vector<RecordColumns> asks{{},
                                  {"t", "u", "y", std::nullopt},
                                  {"t", "u", "y", TimeUnit::kMilliseconds},
                                  {"time", "valve", "position", std::nullopt}};
  for (const RecordColumns& c : asks)
    EXPECT_EQ(Streamed(path, c), Whole(text, path, c))
        << name << " asking " << c.time << ", " << c.input << ", " << c.output;
}

TEST(RecordStream, TheDefaultRunsSignalsReadAsTheWholeTable) {
  const std::string text = SignalsToCsv(Simulate(DefaultScenario()).signals);
  const std::string path = Write("signals.csv", text);
  const RecordFile streamed = ReadRecord(path, {}, 2);
  EXPECT_EQ(streamed.record.t_s.size(), 1001u);
  EXPECT_EQ(Show(streamed), Whole(text, path, {}));
  EXPECT_EQ(Streamed(path, {"t_s", "reference_m", "load_pressure_pa", {}}),
            Whole(text, path, {"t_s", "reference_m", "load_pressure_pa", {}}));
}

TEST(RecordStream, LinesLongerThanAReadBlockAndRowsAcrossBlocks) {
  // 200,000 rows (about 5 MB) cross the 1 MB blocks mid-line; a 3 MB header field too.
  std::string rows = "t,u,y\n";
  for (int i = 0; i < 200'000; ++i) rows += fmt::format("{},{},{}\n", i * 1e-3, i % 7, -i * 0.5);
  ExpectSameRecords("long.csv", rows);
  ExpectSameRecords("long_header.csv", "t,u," + std::string(3 << 20, 'y') + "\n0,1,2\n1,2,3\n");
  ExpectSameRecords("long_field.csv", "t,u,y\n0,1,2\n1,2," + std::string(3 << 20, '7') + "\n");
}

TEST(RecordStream, HostileTextGivesTheSameRecordOrTheSameError) {
  const std::vector<std::pair<std::string, std::string>> cases{
      {"empty", ""},
      {"newline", "\n"},
      {"blank_header", "  \t\r\n0,1,2\n"},
      {"header_only", "t,u,y\n"},
      {"one_row", "t,u,y\n0,1,2"},
      {"no_final_newline", "t,u,y\n0,1,2\n1,3,4"},
      {"crlf", "t,u,y\r\n0,1,2\r\n1,3,4\r\n"},
      {"cr_only", "t,u,y\r0,1,2\r1,3,4\r"},
      {"blank_lines", "t,u,y\n\n \t\r\n0,1,2\n\n1,3,4\n  \n"},
      {"blank_before_first_row_mixed", "t;u;y (mm, abs)\n\n\n0;1;2\n1;3;4\n"},
      {"spaces", "t , u , y\n 0 , 1 , 2 \n 1 , 3 , 4 \n"},
      {"too_few_fields", "t,u,y\n0,1,2\n1,3\n"},
      {"too_many_fields_after_a_bad_number", "t,u,y\n0,x,2\n1,3,4\n2,3,4,5\n"},
      {"bad_time_after_bad_input", "t,u,y\n0,x,2\n1,3,4\nz,3,4\n"},
      {"missing_column", "a,b,c\n0,1,2\n1,3,4\n"},
      {"ambiguous", "t [s],t [ms],u,y\n0,0,1,2\n1,1000,3,4\n"},
      {"units_in_header", "time [ms];valve (V);position (mm)\n0;0,5;12,25\n2;1,5;12,5\n"},
      {"tabs", "t\tu\ty\n0\t1\t2\n0.5\t3\t4\n"},
      {"ms_contradicted", "t (s),u,y\n0,1,2\n10,3,4\n"},
      {"not_increasing", "t,u,y\n0,1,2\n1,3,4\n1,5,6\n0.5,1,1\n"},
      {"not_increasing_in_ms", "t_ms,u,y\n0,1,2\n1e-300,3,4\n2e-300,5,6\n"},
      {"numbers_strtod_takes", "t,u,y\n0,0x10,+2\n1,1e5,-.5\n2,1E-3,4.\n"},
      {"infinite_and_nan", "t,u,y\n0,inf,2\n1,nan,4\n"},
      {"overflow", "t,u,y\n0,1e400,2\n1,3,4\n"},
      {"subnormal", "t,u,y\n0,5e-320,2\n1,3,4\n"},
      {"vertical_tab", "t,u,y\n0,\v1,2\n1,3,4\n"},
      {"nul_in_field", std::string("t,u,y\n0,1\0x,2\n1,3,4\n", 20)},
      {"empty_field", "t,u,y\n0,,2\n1,3,4\n"},
      {"trailing_separator", "t,u,y,\n0,1,2,\n1,3,4,\n"},
      {"bom", "\xEF\xBB\xBFt,u,y\n0,1,2\n1,3,4\n"},
  };
  for (const auto& [name, text] : cases) ExpectSameRecords(name + ".csv", text);
}

TEST(RecordStream, AFolderAndAMissingFileAreNamedAsBefore) {
  EXPECT_EQ(Streamed(::testing::TempDir(), {}),
            "error: " + ::testing::TempDir() + ": a folder, not a data file");
  const std::string missing = ::testing::TempDir() + "/no_such.csv";
  EXPECT_EQ(Streamed(missing, {}),
            "error: " + missing + ": cannot open the data file (does it exist?)");
}

}  // namespace
}  // namespace hydroservo
