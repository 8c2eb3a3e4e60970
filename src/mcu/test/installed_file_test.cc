// The installed firmware is found beside the CLI (PREFIX/bin) and beside the Python module
// (PREFIX/lib/python3/dist-packages/hydroservo), wherever PREFIX is; a build tree has none.

#include "mcu/installed_file.h"

#include <unistd.h>

#include <fstream>

#include <gtest/gtest.h>

namespace hydroservo {
namespace {

TEST(InstalledFile, FoundFromTheCliAndTheModuleOfAPrefixAnywhereAndNotFromABuildTree) {
  const std::filesystem::path root = std::filesystem::temp_directory_path() /
                                     ("hydroservo-installed-" + std::to_string(::getpid()));
  std::filesystem::remove_all(root);
  const std::filesystem::path prefix = root / "unpacked" / "usr";
  const std::filesystem::path relative = "share/hydroservo/firmware/fw.elf";
  std::filesystem::create_directories((prefix / relative).parent_path());
  std::ofstream(prefix / relative) << "elf";
  const auto found = [&](const std::filesystem::path& binary) {
    return InstalledBeside(binary, relative);
  };
  EXPECT_EQ(found(prefix / "bin" / "hydroservo"), prefix / relative);
  EXPECT_EQ(found(prefix / "lib/python3/dist-packages/hydroservo/_core.so"), prefix / relative);
  // Six folders up is beyond any layout we install: not searched.
  EXPECT_FALSE(found(prefix / "a/b/c/d/e/f/tool"));
  EXPECT_FALSE(found(root / "build" / "release" / "hydroservo"));
  EXPECT_FALSE(found(std::filesystem::path("/hydroservo")));
  std::filesystem::remove_all(root);
  // The test binary itself is a file that exists.
  EXPECT_TRUE(std::filesystem::is_regular_file(ThisCodesFile())) << ThisCodesFile();
}

}  // namespace
}  // namespace hydroservo
