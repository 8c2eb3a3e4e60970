#include "io/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "io/test/scratch_folder.h"

namespace hydroservo {
namespace {

namespace fs = std::filesystem;

class AtomicFileTest : public ScratchFolderTest {
 protected:
  // Files in the folder other than `keep`: a leftover temporary would be one.
  int Others(const std::set<std::string>& keep) const {
    int n = 0;
    for (const auto& e : fs::directory_iterator(dir_)) n += keep.count(e.path().filename()) == 0;
    return n;
  }
};

TEST_F(AtomicFileTest, ReplacesAFileWholeAndLeavesNoTemporary) {
  const fs::path p = dir_ / "a.csv";
  WriteFileAtomically(p, "old\n");
  WriteFileAtomically(p, "new\n");
  EXPECT_EQ(ReadBytes(p), "new\n");
  EXPECT_EQ(Others({"a.csv"}), 0);
}

TEST_F(AtomicFileTest, KeepsTheModeOfAPrivateFile) {
  const fs::path p = dir_ / "private.csv";
  WriteFileAtomically(p, "old\n");
  ASSERT_EQ(::chmod(p.c_str(), 0600), 0);
  WriteFileAtomically(p, "new\n");
  struct stat st {};
  ASSERT_EQ(::stat(p.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 07777, 0600u);
  EXPECT_EQ(ReadBytes(p), "new\n");
}

TEST_F(AtomicFileTest, WritesThroughAChainOfLinksAndKeepsThem) {
  fs::create_directories(dir_ / "data");
  WriteFileAtomically(dir_ / "data" / "real.csv", "old\n");
  fs::create_symlink("data/real.csv", dir_ / "hop.csv");  // relative to the link's folder
  fs::create_symlink(dir_ / "hop.csv", dir_ / "out.csv");
  WriteFileAtomically(dir_ / "out.csv", "new\n");
  EXPECT_TRUE(fs::is_symlink(dir_ / "out.csv"));
  EXPECT_TRUE(fs::is_symlink(dir_ / "hop.csv"));
  EXPECT_EQ(ReadBytes(dir_ / "data" / "real.csv"), "new\n");
}

TEST_F(AtomicFileTest, ADanglingLinkCreatesItsTarget) {
  fs::create_symlink("target.csv", dir_ / "link.csv");
  WriteFileAtomically(dir_ / "link.csv", "x\n");
  EXPECT_TRUE(fs::is_symlink(dir_ / "link.csv"));
  EXPECT_EQ(ReadBytes(dir_ / "target.csv"), "x\n");
}

TEST_F(AtomicFileTest, WritesIntoAFifoAndKeepsIt) {
  const fs::path p = dir_ / "pipe";
  ASSERT_EQ(::mkfifo(p.c_str(), 0600), 0);
  // A reader first, non-blocking, so that the writer's open does not wait for one.
  const int reader = ::open(p.c_str(), O_RDONLY | O_NONBLOCK);
  ASSERT_GE(reader, 0);
  WriteFileAtomically(p, "through the fifo\n");
  char buf[64] = {};
  const ssize_t n = ::read(reader, buf, sizeof buf);
  ::close(reader);
  EXPECT_EQ(std::string(buf, n > 0 ? static_cast<std::size_t>(n) : 0), "through the fifo\n");
  EXPECT_TRUE(fs::is_fifo(p));
}

TEST_F(AtomicFileTest, WritesIntoAnOpenDescriptorAsDevStdoutIs) {
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  WriteFileAtomically("/proc/self/fd/" + std::to_string(fds[1]), "to the pipe\n");
  ::close(fds[1]);
  char buf[64] = {};
  const ssize_t n = ::read(fds[0], buf, sizeof buf);
  ::close(fds[0]);
  EXPECT_EQ(std::string(buf, n > 0 ? static_cast<std::size_t>(n) : 0), "to the pipe\n");
}

TEST_F(AtomicFileTest, TwoWritersOfOnePathUseTwoTemporaries) {
  const fs::path p = dir_ / "sweep.csv";
  AtomicFile a(p), b(p);
  EXPECT_NE(a.temporary(), b.temporary());
  a.Write("a\n");
  b.Write("b\n");
  a.Commit();
  b.Commit();
  EXPECT_EQ(ReadBytes(p), "b\n");  // one writer's whole file, never a splice
  EXPECT_EQ(Others({"sweep.csv"}), 0);
}

TEST_F(AtomicFileTest, AnUncommittedFileLeavesTheOldOneAndNoTemporary) {
  const fs::path p = dir_ / "signals.csv";
  WriteFileAtomically(p, "good\n");
  {
    AtomicFile f(p);
    f.Write("half a ro");
    f.Flush();
    EXPECT_EQ(ReadBytes(f.temporary()), "half a ro");
  }
  EXPECT_EQ(ReadBytes(p), "good\n");
  EXPECT_EQ(Others({"signals.csv"}), 0);
}

TEST_F(AtomicFileTest, RefusesAFolderNamingIt) {
  fs::create_directories(dir_ / "out");
  EXPECT_THAT([&] { WriteFileAtomically(dir_ / "out", "x"); },
              ::testing::ThrowsMessage<std::runtime_error>(::testing::HasSubstr("is a folder")));
}

TEST_F(AtomicFileTest, AMissingFolderSaysWhy) {
  EXPECT_THAT([&] { WriteFileAtomically(dir_ / "no" / "a.csv", "x"); },
              ::testing::ThrowsMessage<std::runtime_error>(
                  ::testing::HasSubstr("No such file or directory")));
}

}  // namespace
}  // namespace hydroservo
