#include "io/sweep_manifest.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace hydroservo {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

SweepManifest Shard(int index, int count, long runs, long total) {
  SweepManifest m;
  m.identity = {{"scenario", ""}};
  m.shard_index = index;
  m.shard_count = count;
  m.runs = runs;
  m.runs_total = total;
  return m;
}

TEST(SweepManifest, AHugeShardCountAllocatesNothingAndSaysHowManyAreMissing) {
  // 150 million shards once made a vector of as many names: > 4 GB.
  EXPECT_THAT([] { MergeSweepManifests({Shard(1, 150000000, 2, 300000000)}, {"a"}); },
              ThrowsMessage<std::invalid_argument>(
                  HasSubstr("shard(s) 149999999 of 150000000 are missing")));
  EXPECT_THAT(
      [] {
        MergeSweepManifests({Shard(1, 3, 2, 6), Shard(3, 3, 2, 6)}, {"a", "c"});
      },
      ThrowsMessage<std::invalid_argument>(HasSubstr("shard(s) 2/3 are missing")));
}

TEST(SweepManifest, TheShardsRunsMustAddUpToTheTotal) {
  EXPECT_NO_THROW(MergeSweepManifests({Shard(1, 2, 4, 7), Shard(2, 2, 3, 7)}, {"a", "b"}));
  EXPECT_THAT(
      [] {
        MergeSweepManifests({Shard(1, 2, 4, 9), Shard(2, 2, 3, 9)}, {"a", "b"});
      },
      ThrowsMessage<std::invalid_argument>(
          HasSubstr("count 7 run(s) but the study's runs_total is 9")));
}

TEST(SweepManifest, ACountThatIsNoWholeNumberInRangeIsRefusedNamingIt) {
  const std::filesystem::path p = std::filesystem::temp_directory_path() /
                                  fmt::format("hydroservo-manifest-{}.json", ::getpid());
  for (const char* count : {"4e12", "4000000000000", "-1", "1.5"}) {
    std::ofstream(p) << fmt::format(
        R"({{"identity": {{}}, "shard": {{"index": 1, "count": {}}}, "runs_total": 2, "runs": 2, "failed": 0}})",
        count);
    EXPECT_THAT(
        [&] { ReadSweepManifest(p.string()); },
        ThrowsMessage<std::invalid_argument>(HasSubstr("is not a whole number in 0..2147483647")))
        << count;
  }
  std::filesystem::remove(p);
}

}  // namespace
}  // namespace hydroservo
