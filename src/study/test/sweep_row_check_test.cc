#include "study/sweep_row_check.h"

#include <stdexcept>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "study/sweep.h"

namespace hydroservo {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

// The header of a sweep of one key, as the sweep writes it.
std::vector<std::string> Header() {
  std::string h = SweepHeader({"plant.mass_kg"});
  h.pop_back();  // the end of line
  return SweepFields(h);
}

// A row of a finished run and one of a failed run, as SweepRowCsv writes them.
const std::string kGood =
    "3,20,0.3,0.48,0.1,1e-05,0.1,2e6,0.0389,,,120,900,dopri5,settled,,,12.5,,,,,,,,";
const std::string kFailed =
    "4,1e3,,,,,,,,,,0,0,,failed,,,,,,,,,,step_collapse,\"stopped, \"\"here\"\"\"";

TEST(SweepRowCheck, TheHeaderHasTheTwentySixColumnsOfAOneKeySweep) {
  EXPECT_EQ(Header().size(), 26u);
  EXPECT_EQ(Header().back(), "error");
}

TEST(SweepRowCheck, AcceptsWhatTheSweepWrites) {
  EXPECT_EQ(CheckSweepRow(Header(), kGood), 3);
  EXPECT_EQ(CheckSweepRow(Header(), kFailed), 4);
  EXPECT_EQ(SweepFields(kFailed).back(), "stopped, \"here\"");  // RFC 4180's doubled quotes
}

TEST(SweepRowCheck, ARowCutShortIsRefusedWithItsFieldCount) {
  EXPECT_THAT([] { CheckSweepRow(Header(), "3,20"); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("2 of the header's 26 fields")));
}

TEST(SweepRowCheck, TwoRowsGluedTogetherAreRefused) {
  EXPECT_THAT([] { CheckSweepRow(Header(), kGood.substr(0, 30) + kGood); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("of the header's 26 fields")));
}

TEST(SweepRowCheck, EditedCellsAreRefusedNamingTheColumn) {
  std::string bad = kGood;
  bad.replace(bad.find("0.0389"), 6, "nan");
  EXPECT_THAT([&] { CheckSweepRow(Header(), bad); },
              ThrowsMessage<std::invalid_argument>(
                  HasSubstr("final_position_m \"nan\" is neither empty nor a finite number")));
  bad = kGood;
  bad.replace(bad.find(",120,"), 5, ",1.5,");
  EXPECT_THAT(
      [&] { CheckSweepRow(Header(), bad); },
      ThrowsMessage<std::invalid_argument>(HasSubstr("steps \"1.5\" is not a whole number")));
  EXPECT_THAT([&] { CheckSweepRow(Header(), "-1" + kGood.substr(1)); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("run \"-1\" is not a whole number")));
  EXPECT_THAT([&] { CheckSweepRow(Header(), kFailed.substr(0, kFailed.size() - 1)); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("a quoted field is not closed")));
}

TEST(SweepRowCheck, AMergeNamesTheTableAndLineOfABadRow) {
  const std::string head = SweepHeader({"plant.mass_kg"});
  const std::string table = head + kGood + "\n3,20\n";
  EXPECT_THAT([&] { MergeSweepTables({table}, 2, {"s/sweep.csv"}); },
              ThrowsMessage<std::invalid_argument>(
                  HasSubstr("s/sweep.csv line 3: 2 of the header's 26 fields")));
  EXPECT_THAT([&] { MergeSweepTables({head + kGood}, 1, {"s/sweep.csv"}); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("s/sweep.csv: the last row is cut")));
}

}  // namespace
}  // namespace hydroservo
