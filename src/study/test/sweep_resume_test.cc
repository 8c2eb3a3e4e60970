#include "study/sweep_resume.h"

#include <stdexcept>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "study/sweep.h"

namespace hydroservo {
namespace {

const std::vector<std::string> kKeys{"plant.mass_kg"};

// A row of run `index` of a one-key sweep, as SweepRowCsv writes a settled one.
std::string Row(long index) {
  return std::to_string(index) +
         ",20,0.3,0.48,0.1,1e-05,0.1,2e6,0.0389,,,120,900,dopri5,settled,,,12.5,,,,,,,,\n";
}

TEST(SweepResume, KeepsTheCompleteRowsAndCutsTheRowTheInterruptCut) {
  const std::string head = SweepHeader(kKeys);
  const std::string whole = head + Row(0) + Row(1);
  const ResumedTable t = ResumeSweepTable(whole + Row(2).substr(0, 9), kKeys, 0, 1);
  EXPECT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.bytes, static_cast<long long>(whole.size()));
  EXPECT_EQ(t.rows[1][0], "1");
}

TEST(SweepResume, StopsAtARowOutOfTheShardsOrder) {
  const std::string head = SweepHeader(kKeys);
  // Shard 2/3 runs 1, 4, 7, ...: a row of run 5 after run 4 is no row of it.
  const std::string kept = head + Row(1) + Row(4);
  const ResumedTable t = ResumeSweepTable(kept + Row(5) + Row(7), kKeys, 1, 3);
  EXPECT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.bytes, static_cast<long long>(kept.size()));
}

TEST(SweepResume, StopsAtADamagedRow) {
  const std::string head = SweepHeader(kKeys);
  const ResumedTable t = ResumeSweepTable(head + Row(0) + "1,20\n" + Row(2), kKeys, 0, 1);
  EXPECT_EQ(t.rows.size(), 1u);
}

TEST(SweepResume, AnEmptyTableResumesFromItsHeaderOrNothing) {
  EXPECT_EQ(ResumeSweepTable(SweepHeader(kKeys), kKeys, 0, 1).rows.size(), 0u);
  EXPECT_EQ(ResumeSweepTable("", kKeys, 0, 1).bytes, 0);
  EXPECT_EQ(ResumeSweepTable(SweepHeader(kKeys).substr(0, 7), kKeys, 0, 1).bytes, 0);
  EXPECT_THAT(
      [] { ResumeSweepTable(SweepHeader({"plant.bulk_modulus_pa"}), kKeys, 0, 1); },
      ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr("not this study's")));
}

}  // namespace
}  // namespace hydroservo
