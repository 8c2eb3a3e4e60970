// A rig's CSV read as it is: any time column, comma, semicolon or tab, time in s or ms, units in
// the header.

#include "io/record_csv.h"

#include <cstdio>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "io/csv_table.h"

namespace hydroservo {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

std::string Write(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  FILE* f = std::fopen(path.c_str(), "w");
  std::fputs(text.c_str(), f);
  std::fclose(f);
  return path;
}

std::string ErrorOf(const std::string& path, const RecordColumns& c) {
  try {
    ReadRecord(path, c, 2);
  } catch (const CsvError& e) {
    return e.what();
  }
  return "no error";
}

TEST(RecordCsv, SemicolonsDecimalCommasAndMillisecondsInTheHeader) {
  const std::string path =
      Write("rig_semicolon.csv", "time [ms];valve (V);position (mm)\n0;0,5;12,25\n2;1,5;12,5\n");
  const RecordFile f = ReadRecord(path, {"time", "valve", "position", std::nullopt}, 2);
  EXPECT_THAT(f.record.t_s, ElementsAre(0.0, 0.002));  // the header's [ms], read as seconds
  EXPECT_THAT(f.record.u, ElementsAre(0.5, 1.5));
  EXPECT_THAT(f.record.y, ElementsAre(12.25, 12.5));
  // The header holds ';' only: nothing to say.
  EXPECT_EQ(f.notes, "");
  // The whole header text names the column too.
  const RecordFile g = ReadRecord(path, {"time [ms]", "valve (V)", "position (mm)", {}}, 2);
  EXPECT_EQ(g.record.y, f.record.y);
}

TEST(RecordCsv, TabsAndAnAmbiguousHeaderSayWhichSeparatorWasUsed) {
  const std::string tabs = Write("rig_tab.csv", "t\tu\ty\n0\t1\t2\n0.5\t3\t4\n");
  const RecordFile f = ReadRecord(tabs, {"t", "u", "y", TimeUnit::kSeconds}, 2);
  EXPECT_THAT(f.record.t_s, ElementsAre(0.0, 0.5));
  EXPECT_THAT(f.record.y, ElementsAre(2.0, 4.0));
  // A comma in a unit: the separator is the one that splits the rows as the header.
  const std::string mixed =
      Write("rig_mixed.csv", "t_ms;u_v;position (mm, absolute)\n0;1;2\n1;3;4\n");
  const RecordFile g = ReadRecord(mixed, {"t_ms", "u_v", "position", std::nullopt}, 2);
  EXPECT_THAT(g.record.t_s, ElementsAre(0.0, 0.001));  // the _ms suffix
  EXPECT_THAT(g.notes, HasSubstr("read as ';'-separated"));
}

TEST(RecordCsv, ATimeUnitThatIsNotStatedIsAssumedAloudAndAContradictionIsRefused) {
  const std::string path = Write("rig_time.csv", "time,u,y\n0,1,2\n10,3,4\n");
  const RecordFile s = ReadRecord(path, {"time", "u", "y", std::nullopt}, 2);
  EXPECT_THAT(s.record.t_s, ElementsAre(0.0, 10.0));
  EXPECT_THAT(s.notes, HasSubstr("states no unit: read as seconds"));
  const RecordFile ms = ReadRecord(path, {"time", "u", "y", TimeUnit::kMilliseconds}, 2);
  EXPECT_THAT(ms.record.t_s, ElementsAre(0.0, 0.01));
  EXPECT_EQ(ms.notes, "");
  const std::string stated = Write("rig_stated.csv", "time (s),u,y\n0,1,2\n10,3,4\n");
  EXPECT_THAT(ErrorOf(stated, {"time", "u", "y", TimeUnit::kMilliseconds}),
              HasSubstr("rig_stated.csv:1: --time-unit ms contradicts the header \"time (s)\""));
  EXPECT_THROW(ParseTimeUnit("min"), std::invalid_argument);
}

TEST(RecordCsv, ABareNameThatMatchesTwoColumnsIsRefused) {
  const std::string path = Write("rig_two.csv", "t_s,p [bar],p [mm]\n0,1,2\n1,3,4\n");
  EXPECT_THAT(ErrorOf(path, {"t_s", "p [bar]", "p", std::nullopt}),
              HasSubstr("\"p\" names more than one column"));
  const RecordFile f = ReadRecord(path, {"t_s", "p [bar]", "p [mm]", std::nullopt}, 2);
  EXPECT_THAT(f.record.y, ElementsAre(2.0, 4.0));
}

TEST(RecordCsv, TextReadsAsTheSameFileWould) {
  const std::string text = "t_s,command_v,position_m\n0,1,0\n\n0.001,1,0.002\n0.002,0.5,0.003\n";
  const CsvTable from_text = ParseCsv(text, "given.csv");
  const CsvTable from_file = ReadCsv(Write("given.csv", text));
  EXPECT_EQ(from_text.fields, from_file.fields);
  EXPECT_EQ(from_text.row_lines, from_file.row_lines);
  EXPECT_THAT(from_text.row_lines, ElementsAre(2, 4, 5));  // the blank line 3 is skipped
  const IoRecord r = RecordFromTable(from_text, {}, 2).record;
  EXPECT_THAT(r.y, ElementsAre(0, 0.002, 0.003));
  EXPECT_EQ(r.name, "given.csv");
}

TEST(RecordCsv, AFolderIsNamedAsSuch) {
  EXPECT_THAT(ErrorOf(::testing::TempDir(), {}), HasSubstr("a folder, not a data file"));
}

}  // namespace
}  // namespace hydroservo
