// Echoes of the user's input in messages: a line's worth, cut at a character, control
// characters shown.

#include "io/echo.h"

#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "io/csv_table.h"
#include "io/toml_reader.h"

namespace hydroservo {
namespace {

using ::testing::HasSubstr;

TEST(CutEcho, AShortTextIsWhole) { EXPECT_EQ(CutEcho("mass_kg"), "mass_kg"); }

TEST(CutEcho, ALongTextIsCutAndSaysItsSize) {
  const std::string ten_megabytes(10'000'000, 'x');
  EXPECT_EQ(CutEcho(ten_megabytes), std::string(60, 'x') + "... (10000000 bytes)");
}

TEST(CutEcho, TheCutFallsBetweenUtf8Characters) {
  // 59 ASCII bytes then "°" (C2 B0): byte 60 is the degree sign's second byte.
  const std::string text = std::string(59, 'a') + "\xC2\xB0" + "tail";
  EXPECT_EQ(CutEcho(text), std::string(59, 'a') + "... (65 bytes)");
}

TEST(CutEcho, ControlCharactersShowAsEscapes) { EXPECT_EQ(CutEcho("t\r1\t\x01"), "t\\r1\\t\\x01"); }

TEST(CutEcho, ACsvFieldOf10MegabytesIsNotEchoedWhole) {
  const CsvTable t = ParseCsv("t_s,v\n0," + std::string(10'000'000, '7') + "x\n", "big.csv");
  try {
    t.Column("v");
    FAIL() << "read";
  } catch (const CsvError& e) {
    EXPECT_LT(std::string(e.what()).size(), 200u);
    EXPECT_THAT(e.what(), HasSubstr("big.csv:2: column v: \"7777"));
    EXPECT_THAT(e.what(), HasSubstr("... (10000001 bytes)\" is not a finite number"));
  }
}

TEST(CutEcho, AFileWithCarriageReturnsOnlyListsALineOfColumns) {
  std::string text = "t_s,u,y";
  for (int i = 0; i < 100'000; ++i) {
    text += '\r';
    text += std::to_string(i);
    text += ",1,2";
  }
  const CsvTable t = ParseCsv(text, "mac.csv");
  try {
    t.Index("position_m");
    FAIL() << "found";
  } catch (const CsvError& e) {
    EXPECT_LT(std::string(e.what()).size(), 1000u);
    EXPECT_THAT(e.what(), HasSubstr("mac.csv:1: no column \"position_m\"; the columns are: t_s, u, "
                                    "y\\r0, 1, 2\\r1"));
    EXPECT_THAT(e.what(), HasSubstr(" and 199991 more"));
  }
}

TEST(CutEcho, AnUnknownTomlKeyOf10MegabytesIsCut) {
  const std::string key(10'000'000, 'k');
  const toml::table t = ParseToml("[plant]\n" + key + " = 1\n", "s.toml");
  TomlTableReader r(*t["plant"].as_table(), "s.toml", "plant");
  try {
    r.RejectUnknownKeys();
    FAIL() << "accepted";
  } catch (const UnknownKeyError& e) {
    EXPECT_LT(std::string(e.what()).size(), 300u);
    EXPECT_THAT(e.what(), HasSubstr("unknown key \"kkkk"));
  }
}

}  // namespace
}  // namespace hydroservo
