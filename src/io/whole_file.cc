#include "io/whole_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include <fmt/format.h>

namespace hydroservo {
namespace {

constexpr std::size_t kBlockBytes = std::size_t{1} << 16;

std::invalid_argument Failure(const std::filesystem::path& path, const char* what, int error) {
  return std::invalid_argument(
      fmt::format("{}: cannot {} the file ({})", path.string(), what, std::strerror(error)));
}

}  // namespace

std::string ReadWholeFile(const std::filesystem::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw Failure(path, "open", errno);
  std::string bytes;
  struct stat st {};
  // A regular file's size reserves once; a pipe grows as it comes.
  if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode))
    bytes.reserve(static_cast<std::size_t>(st.st_size));
  char block[kBlockBytes];
  for (;;) {
    const ssize_t n = ::read(fd, block, sizeof block);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int error = errno;
      ::close(fd);
      throw Failure(path, "read", error);
    }
    if (n == 0) break;
    bytes.append(block, static_cast<std::size_t>(n));
  }
  ::close(fd);
  return bytes;
}

}  // namespace hydroservo
