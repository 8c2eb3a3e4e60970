// The nesting bound on TOML text: deep keys and values refused with the line, before toml++
// recurses on them; dots in strings, numbers and quoted keys not counted.

#include "io/toml_nesting.h"

#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "io/toml_reader.h"

namespace hydroservo {
namespace {

using ::testing::HasSubstr;

std::string Parts(int n, const std::string& part) {
  std::string key = part;
  for (int i = 1; i < n; ++i) key += "." + part;
  return key;
}

std::string ErrorOf(const std::string& text) {
  try {
    ParseToml(text, "deep.toml");
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "no error";
}

TEST(TomlNesting, ADottedKeyOf100000PartsIsRefusedWithItsLine) {
  const std::string text = "# a scenario\n" + Parts(100'000, "a") + " = 1\n";
  EXPECT_THAT(ErrorOf(text), HasSubstr("deep.toml:2: a dotted key or [table] name nests more "
                                       "than 32 deep"));
}

TEST(TomlNesting, ATableNameOf100000PartsIsRefused) {
  EXPECT_THAT(ErrorOf("x = 1\n\n[" + Parts(100'000, "t") + "]\n"), HasSubstr("deep.toml:3:"));
  EXPECT_THAT(ErrorOf("[[" + Parts(100, "t") + "]]\n"), HasSubstr("deep.toml:1:"));
}

TEST(TomlNesting, AKeyInAnInlineTableCountsToo) {
  EXPECT_THAT(ErrorOf("x = { y = 1, " + Parts(33, "b") + " = 2 }\n"),
              HasSubstr("a dotted key or [table] name"));
}

TEST(TomlNesting, ValuesNestedDeeperThanTheBoundAreRefused) {
  const std::string deep = std::string(33, '[') + std::string(33, ']');
  EXPECT_THAT(ErrorOf("v = " + deep + "\n"),
              HasSubstr("deep.toml:1: inline tables and arrays nest more than 32 deep"));
  std::string tables = "v = ";
  for (int i = 0; i < 33; ++i) tables += "{ k = ";
  tables += "1" + std::string(33, '}');
  EXPECT_THAT(ErrorOf(tables + "\n"), HasSubstr("inline tables and arrays nest"));
}

TEST(TomlNesting, TheBoundItselfParses) {
  const toml::table t =
      ParseToml(Parts(32, "a") + " = 7\n[" + Parts(32, "b") + "]\nc = " + std::string(32, '[') +
                    std::string(32, ']') + "\n",
                "deep.toml");
  EXPECT_EQ(t.at_path(Parts(32, "a")).value<int>(), 7);
  EXPECT_TRUE(t.at_path(Parts(32, "b")).is_table());
}

TEST(TomlNesting, DotsInStringsNumbersCommentsAndQuotedKeysAreNotParts) {
  const std::string dots = Parts(1000, "x");
  std::string floats = "values = [";
  for (int i = 0; i < 1000; ++i) floats += (i ? ", " : "") + std::string("1.5");
  floats += "]\n";
  const std::string text = "name = \"" + dots + "\"\n'" + dots + "' = 1\ntext = '''\n" + dots +
                           " = 3\n'''\n" + floats + "# " + dots + "\n" + Parts(32, "k") + " = 2\n";
  EXPECT_EQ(ErrorOf(text), "no error");
  // The line count survives a multi-line string: the bad key is on line 6.
  EXPECT_THAT(ErrorOf("s = \"\"\"\n\n\n\"\"\"\n\n" + Parts(33, "a") + " = 1\n"),
              HasSubstr("deep.toml:6:"));
}

}  // namespace
}  // namespace hydroservo
