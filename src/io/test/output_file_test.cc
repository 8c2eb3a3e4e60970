#include "io/output_file.h"

#include <sys/stat.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "io/run_manifest.h"
#include "io/test/scratch_folder.h"

namespace hydroservo {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

class OutputFileTest : public ScratchFolderTest {};

TEST_F(OutputFileTest, IsListedInItsFoldersManifestBesideARunsFiles) {
  {
    RunFiles run(dir_);
    run.Add("signals.csv").Write("t_s\n0\n");
    run.Commit({{"command", "simulate"}});
  }
  {
    OutputFile bode(dir_ / "bode.csv", "identify");
    bode.Commit("frequency_rad_s\n1\n", {{"command", "identify"}});
  }
  const nlohmann::json m = nlohmann::json::parse(ReadBytes(dir_ / kRunManifest));
  ASSERT_EQ(m.at("files").size(), 2u);
  EXPECT_EQ(m.at("files")[1].at("name"), "bode.csv");
  EXPECT_EQ(m.at("files")[1].at("bytes"), 18);
  EXPECT_EQ(ReadRunFile(dir_ / "bode.csv"), "frequency_rad_s\n1\n");
  EXPECT_EQ(ReadRunFile(dir_ / "signals.csv"), "t_s\n0\n");
}

// Two commands writing files into one folder (two identify runs in the working folder) both
// commit: neither holds the folder through its work.
TEST_F(OutputFileTest, TwoFilesOfTwoCommandsShareAFolder) {
  OutputFile first(dir_ / "a.toml", "tune");
  OutputFile second(dir_ / "b.csv", "analyze");
  second.Commit("frequency_rad_s\n1\n", {{"command", "analyze"}});
  first.Commit("[controller]\n", {{"command", "tune"}});
  const nlohmann::json m = nlohmann::json::parse(ReadBytes(dir_ / kRunManifest));
  EXPECT_EQ(m.at("files").size(), 2u);
  EXPECT_EQ(ReadRunFile(dir_ / "a.toml"), "[controller]\n");
  EXPECT_EQ(ReadRunFile(dir_ / "b.csv"), "frequency_rad_s\n1\n");
}

// A folder a run holds is waited for, not refused at once: the commit lands once it is free.
TEST_F(OutputFileTest, ACommitWaitsForAFolderInUse) {
  OutputFile file(dir_ / "bode.csv", "identify");
  auto held = std::make_unique<OutputFolder>(dir_, "simulate");
  std::thread release([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    held.reset();
  });
  file.Commit("frequency_rad_s\n1\n", {{"command", "identify"}});
  release.join();
  EXPECT_EQ(ReadRunFile(dir_ / "bode.csv"), "frequency_rad_s\n1\n");
}

TEST_F(OutputFileTest, AMissingFolderIsRefusedNotMade) {
  EXPECT_THAT([&] { OutputFile f(dir_ / "no" / "such" / "b.csv", "identify"); },
              ThrowsMessage<std::runtime_error>(
                  HasSubstr("the folder " + (dir_ / "no" / "such").string() + " does not exist")));
  EXPECT_FALSE(fs::exists(dir_ / "no"));
}

TEST_F(OutputFileTest, AFifoIsWrittenInPlaceWithNoLockNorManifest) {
  const fs::path fifo = dir_ / "pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::string got;
  std::thread reader([&] { got = ReadBytes(fifo); });
  {
    OutputFile f(fifo, "tune");
    f.Commit("[controller]\n", {{"command", "tune"}});
  }
  reader.join();
  EXPECT_EQ(got, "[controller]\n");
  EXPECT_FALSE(fs::exists(dir_ / kRunManifest));
  EXPECT_FALSE(fs::exists(dir_ / ".hydroservo-lock"));
}

}  // namespace
}  // namespace hydroservo
