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
  EXPECT_NO_THROW(ReadRunFile(dir_ / "signals.csv"));
  EXPECT_NO_THROW(ReadRunFile(dir_ / "metrics.json"));
}

TEST_F(RunManifestTest, AnEditedFileIsRefused) {
  CommitPair("t_s\n0\n", "{}\n");
  std::ofstream(dir_ / "signals.csv", std::ios::app) << "1\n";
  EXPECT_THAT([&] { ReadRunFile(dir_ / "signals.csv"); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("not the 6 bytes")));
}

TEST_F(RunManifestTest, AFolderWhoseRunStoppedCommittingIsRefused) {
  CommitPair("a\n", "{}\n");
  std::ofstream(dir_ / kRunManifest) << R"({"complete": false, "files": ["signals.csv"]})";
  EXPECT_THAT([&] { ReadRunFile(dir_ / "metrics.json"); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("stopped while committing")));
}

TEST_F(RunManifestTest, AFileWithoutAManifestOrNotInItIsReadAsItIs) {
  std::ofstream(dir_ / "mine.csv") << "t_s\n";
  EXPECT_NO_THROW(ReadRunFile(dir_ / "mine.csv"));
  CommitPair("a\n", "{}\n");
  EXPECT_NO_THROW(ReadRunFile(dir_ / "mine.csv"));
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
  EXPECT_NO_THROW(ReadRunFile(dir_ / "signals.csv"));
  int others = 0;
  for (const auto& e : fs::directory_iterator(dir_)) others += e.path().extension() == ".partial";
  EXPECT_EQ(others, 0);
}

// A simulate into a sweep's folder: the manifest keeps the sweep's entries, so its table stays
// protected, each file under the run that wrote it.
TEST_F(RunManifestTest, ASecondRunKeepsTheFirstsFilesListedAndProtected) {
  {
    RunFiles sweep(dir_);
    sweep.Add("sweep.csv").Write("run\n0\n");
    sweep.Commit({{"command", "sweep"}});
  }
  CommitPair("abc", "{}\n");
  const nlohmann::json m = Manifest();
  ASSERT_EQ(m.at("files").size(), 3u);
  EXPECT_EQ(m.at("files")[0].at("name"), "sweep.csv");
  EXPECT_EQ(m.at("runs")[m.at("files")[0].at("run").get<int>()].at("command"), "sweep");
  EXPECT_EQ(m.at("runs")[m.at("files")[1].at("run").get<int>()].at("command"), "test");
  EXPECT_EQ(m.at("identity").at("command"), "test");
  std::ofstream(dir_ / "sweep.csv", std::ios::app) << "1\n";
  EXPECT_THAT([&] { ReadRunFile(dir_ / "sweep.csv"); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("not the 6 bytes")));
}

TEST_F(RunManifestTest, TheSameRunAgainReplacesItsEntriesAndARemovedFileGoes) {
  CommitPair("a\n", "{}\n");
  {
    RunFiles again(dir_);
    again.Add("signals.csv").Write("b\n");
    again.Remove("metrics.json");
    again.Commit({{"command", "test"}});
  }
  const nlohmann::json m = Manifest();
  ASSERT_EQ(m.at("runs").size(), 1u);
  ASSERT_EQ(m.at("files").size(), 1u);
  EXPECT_EQ(m.at("files")[0].at("name"), "signals.csv");
  EXPECT_FALSE(fs::exists(dir_ / "metrics.json"));
  EXPECT_EQ(ReadRunFile(dir_ / "signals.csv"), "b\n");
}

// A commit stopped between its renames: the files it was replacing are refused, the others read.
TEST_F(RunManifestTest, AStoppedCommitRefusesOnlyTheFilesItWasReplacing) {
  {
    RunFiles sweep(dir_);
    sweep.Add("sweep.csv").Write("run\n");
    sweep.Commit({{"command", "sweep"}});
  }
  nlohmann::json m = Manifest();
  m["complete"] = false;
  m["committing"] = {"signals.csv"};
  std::ofstream(dir_ / kRunManifest) << m.dump();
  std::ofstream(dir_ / "signals.csv") << "half\n";
  EXPECT_THAT([&] { ReadRunFile(dir_ / "signals.csv"); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("stopped while committing")));
  EXPECT_EQ(ReadRunFile(dir_ / "sweep.csv"), "run\n");
}

// The bytes checked are the bytes given, not the file read again: what a reader parsed.
TEST_F(RunManifestTest, ChecksTheBytesParsedNotTheFileAgain) {
  CommitPair("abc", "{}\n");
  EXPECT_NO_THROW(CheckRunBytes(dir_ / "signals.csv", "abc"));
  EXPECT_THAT([&] { CheckRunBytes(dir_ / "signals.csv", "abd"); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("3 bytes and SHA-256")));
  RunFileCheck pieces(dir_ / "signals.csv");
  pieces.Update("a");
  pieces.Update("bc");
  EXPECT_NO_THROW(pieces.Finish());
  EXPECT_NO_THROW(pieces.Finish());  // a reader that looks past the end twice
}

// sweep --resume's checkpoint: the digest of what is written so far, which goes on to the whole.
TEST_F(RunManifestTest, ADigestSoFarIsTheDigestOfThePrefixAndTheWholeGoesOn) {
  AtomicFile f(dir_ / "t.csv");
  f.Write("ab");
  f.Flush();
  EXPECT_EQ(f.bytes(), 2);
  Sha256 prefix;
  prefix.Update("ab");
  EXPECT_EQ(f.sha256_so_far(), prefix.Hex());
  f.Write("c");
  f.Commit();
  // FIPS 180-4's example: SHA-256("abc").
  EXPECT_EQ(f.sha256(), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

}  // namespace
}  // namespace hydroservo
