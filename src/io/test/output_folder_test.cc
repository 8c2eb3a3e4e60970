#include "io/output_folder.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "io/test/scratch_folder.h"

namespace hydroservo {
namespace {

namespace fs = std::filesystem;

class OutputFolderTest : public ScratchFolderTest {
 protected:
  const fs::path& root_ = dir_;
};

TEST_F(OutputFolderTest, ASecondHolderIsRefusedNamingTheFirst) {
  const OutputFolder first(root_ / "out", "sweep");
  EXPECT_THAT([&] { OutputFolder second(root_ / "out", "simulate"); },
              ::testing::ThrowsMessage<std::runtime_error>(::testing::HasSubstr(fmt::format(
                  "the output folder is in use by hydroservo sweep (process {})", ::getpid()))));
}

TEST_F(OutputFolderTest, TheFolderIsFreeAgainOnceReleased) {
  { const OutputFolder first(root_ / "out", "sweep"); }
  EXPECT_NO_THROW(OutputFolder(root_ / "out", "simulate"));
}

TEST_F(OutputFolderTest, RemovesADeadRunsTemporariesAndKeepsALiveOnes) {
  const fs::path dir = root_ / "out";
  fs::create_directories(dir);
  // No process has an id above the kernel's limit of 2^22.
  const fs::path dead = dir / "signals.csv.999999999-0badf00d.partial";
  const fs::path live = dir / fmt::format("bode.csv.{}-00c0ffee.partial", ::getppid());
  const fs::path data = dir / "signals.csv";
  // Not ours to remove: an interrupted sweep's table (--resume continues it), another tool's.
  const fs::path sweep = dir / "sweep.csv.partial", other = dir / "video.mp4.partial",
                 not_hex = dir / "a.csv.999999999-notahex.partial";
  for (const fs::path& p : {dead, live, data, sweep, other, not_hex}) std::ofstream(p) << "x\n";
  const OutputFolder folder(dir, "simulate");
  EXPECT_FALSE(fs::exists(dead));
  EXPECT_TRUE(fs::exists(live));
  EXPECT_TRUE(fs::exists(data));
  EXPECT_TRUE(fs::exists(sweep));
  EXPECT_TRUE(fs::exists(other));
  EXPECT_TRUE(fs::exists(not_hex));
}

// A killed plot's staging folder (report/render.h) goes as a killed run's temporary does.
TEST_F(OutputFolderTest, RemovesADeadRunsFigureStagingFolder) {
  const fs::path dir = root_ / "out";
  const fs::path dead = dir / ".hydroservo-figures.999999999-0badf00d.partial";
  const fs::path live = dir / fmt::format(".hydroservo-figures.{}-00c0ffee.partial", ::getppid());
  for (const fs::path& p : {dead, live}) {
    fs::create_directories(p);
    std::ofstream(p / "figures.gp") << "plot x\n";
  }
  const OutputFolder folder(dir, "plot");
  EXPECT_FALSE(fs::exists(dead));
  EXPECT_TRUE(fs::exists(live / "figures.gp"));
}

TEST_F(OutputFolderTest, AFolderItMadeAndLeftEmptyIsRemoved) {
  { const OutputFolder unused(root_ / "new", "simulate"); }
  EXPECT_FALSE(fs::exists(root_ / "new"));
  {
    const OutputFolder used(root_ / "used", "simulate");
    std::ofstream(root_ / "used" / "signals.csv") << "x\n";
  }
  EXPECT_TRUE(fs::exists(root_ / "used" / "signals.csv"));
  fs::create_directories(root_ / "mine");
  { const OutputFolder existing(root_ / "mine", "simulate"); }
  EXPECT_TRUE(fs::is_directory(root_ / "mine"));  // the user's folder, kept
  // The parents it made for the folder go too, up to the user's own.
  { const OutputFolder deep(root_ / "mine" / "a" / "b/", "simulate"); }
  EXPECT_FALSE(fs::exists(root_ / "mine" / "a"));
  EXPECT_TRUE(fs::is_directory(root_ / "mine"));
}

TEST_F(OutputFolderTest, AFileInTheWayIsNamed) {
  std::ofstream(root_ / "file") << "x\n";
  EXPECT_THAT([&] { OutputFolder f(root_ / "file", "simulate"); },
              ::testing::ThrowsMessage<std::runtime_error>(
                  ::testing::HasSubstr("file: cannot create the output folder")));
}

}  // namespace
}  // namespace hydroservo
