#include "io/run_manifest.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "io/test/scratch_folder.h"

namespace hydroservo {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

class RunManifestTest : public ScratchFolderTest {
 protected:
  void CommitPair(const std::string& a, const std::string& b) {
    RunFiles files(dir_);
    files.Add("signals.csv").Write(a);
    files.Add("metrics.json").Write(b);
    files.Commit({{"command", "test"}});
  }
  nlohmann::json Manifest() const { return nlohmann::json::parse(ReadBytes(dir_ / kRunManifest)); }
};

TEST_F(RunManifestTest, NamesEachFileWithItsSizeAndSha256) {
  CommitPair("abc", "{}\n");
  const nlohmann::json m = Manifest();
  EXPECT_TRUE(m.at("complete").get<bool>());
  EXPECT_EQ(m.at("identity").at("command"), "test");
  ASSERT_EQ(m.at("files").size(), 2u);
  EXPECT_EQ(m.at("files")[0].at("name"), "signals.csv");
  EXPECT_EQ(m.at("files")[0].at("bytes"), 3);
  // FIPS 180-4's example: SHA-256("abc").
  EXPECT_EQ(m.at("files")[0].at("sha256"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(ReadBytes(dir_ / "metrics.json"), "{}\n");
  EXPECT_NO_THROW(CheckRunFile(dir_ / "signals.csv"));
  EXPECT_NO_THROW(CheckRunFile(dir_ / "metrics.json"));
}

TEST_F(RunManifestTest, AnEditedFileIsRefused) {
  CommitPair("t_s\n0\n", "{}\n");
  std::ofstream(dir_ / "signals.csv", std::ios::app) << "1\n";
  EXPECT_THAT([&] { CheckRunFile(dir_ / "signals.csv"); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("not the 6 bytes")));
}

TEST_F(RunManifestTest, AFolderWhoseRunStoppedCommittingIsRefused) {
  CommitPair("a\n", "{}\n");
  std::ofstream(dir_ / kRunManifest) << R"({"complete": false, "files": ["signals.csv"]})";
  EXPECT_THAT([&] { CheckRunFile(dir_ / "metrics.json"); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("stopped while committing")));
}

TEST_F(RunManifestTest, AFileWithoutAManifestOrNotInItIsReadAsItIs) {
  std::ofstream(dir_ / "mine.csv") << "t_s\n";
  EXPECT_NO_THROW(CheckRunFile(dir_ / "mine.csv"));
  CommitPair("a\n", "{}\n");
  EXPECT_NO_THROW(CheckRunFile(dir_ / "mine.csv"));
}

TEST_F(RunManifestTest, AFullDiskReplacesNothing) {
  CommitPair("old signals\n", "old metrics\n");
  const std::string manifest = ReadBytes(dir_ / kRunManifest);
  fs::remove(dir_ / "metrics.json");
  fs::create_symlink("/dev/full", dir_ / "metrics.json");  // written in place: no space left
  EXPECT_THAT([&] { CommitPair("new signals\n", "new metrics\n"); },
              ThrowsMessage<std::runtime_error>(HasSubstr("No space left on device")));
  EXPECT_EQ(ReadBytes(dir_ / "signals.csv"), "old signals\n");
  EXPECT_EQ(ReadBytes(dir_ / kRunManifest), manifest);
  EXPECT_NO_THROW(CheckRunFile(dir_ / "signals.csv"));
  int others = 0;
  for (const auto& e : fs::directory_iterator(dir_)) others += e.path().extension() == ".partial";
  EXPECT_EQ(others, 0);
}

}  // namespace
}  // namespace hydroservo
