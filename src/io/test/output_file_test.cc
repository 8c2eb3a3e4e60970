#include "io/output_file.h"

#include <sys/stat.h>

#include <filesystem>
#include <fstream>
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

TEST_F(OutputFileTest, HoldsItsFolderFromTheStart) {
  const OutputFile first(dir_ / "a.toml", "tune");
  EXPECT_THAT([&] { OutputFile second(dir_ / "b.csv", "analyze"); },
              ThrowsMessage<std::runtime_error>(HasSubstr("in use by hydroservo tune")));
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
