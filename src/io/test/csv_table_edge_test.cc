// What a spreadsheet or the tool itself writes reads back: a UTF-8 byte order mark, subnormal
// numbers; and the tool writes no denormal noise for a signal that has settled to 0.

#include <cmath>
#include <limits>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "io/csv_table.h"
#include "io/signals_csv.h"
#include "simulation/signal_log.h"

namespace hydroservo {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

TEST(CsvTableEdge, AUtf8ByteOrderMarkIsNotPartOfTheFirstName) {
  const CsvTable t = ParseCsv("\xEF\xBB\xBFt_s,y\n0,1\n0.5,2\n", "excel.csv");
  EXPECT_EQ(t.names.front(), "t_s");
  EXPECT_THAT(t.Column("t_s"), ElementsAre(0.0, 0.5));
}

TEST(CsvTableEdge, ASubnormalIsAFiniteNumber) {
  const CsvTable t = ParseCsv("t_s,v\n0,5.58e-309\n1,-4.9e-324\n", "signals.csv");
  const std::vector<double> v = t.Column("v");
  EXPECT_EQ(std::fpclassify(v[0]), FP_SUBNORMAL);
  EXPECT_DOUBLE_EQ(v[0], 5.58e-309);
  EXPECT_EQ(v[1], -std::numeric_limits<double>::denorm_min());
}

TEST(CsvTableEdge, ANumberBeyondTheLargestDoubleIsStillRefused) {
  const CsvTable t = ParseCsv("t_s,v\n0,1e309\n", "big.csv");
  try {
    t.Column("v");
    FAIL() << "1e309 read";
  } catch (const CsvError& e) {
    EXPECT_THAT(e.what(), HasSubstr("big.csv:2: column v: \"1e309\" is not a finite number"));
  }
}

TEST(CsvTableEdge, ASettledSignalIsWrittenAsZeroNotDenormalNoise) {
  SignalLog log({"t_s", "velocity_m_s"});
  const double subnormal = 5.58e-309;
  ASSERT_EQ(std::fpclassify(subnormal), FP_SUBNORMAL);
  log.Append(std::vector<double>{0.0, subnormal});
  log.Append(std::vector<double>{0.001, -subnormal});
  log.Append(std::vector<double>{0.002, std::numeric_limits<double>::min()});
  const std::string csv = SignalsToCsv(log);
  EXPECT_EQ(csv, "t_s,velocity_m_s\n0,0\n0.001,0\n0.002,2.2250738585072014e-308\n");
  EXPECT_THAT(ParseCsv(csv, "signals.csv").Column("velocity_m_s"),
              ElementsAre(0.0, 0.0, std::numeric_limits<double>::min()));
}

}  // namespace
}  // namespace hydroservo
