#include "io/output_folder.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <stdexcept>
#include <system_error>

#include <fmt/format.h>

#include "io/atomic_file.h"

namespace hydroservo {
namespace {

constexpr std::string_view kPartial = ".partial";

// The process that writes a temporary NAME.PID-XXXXXXXX.partial (AtomicFile: eight hex digits),
// or 0 for another name, which is not hydroservo's to remove (another tool's download, a sweep's
// sweep.csv.partial that --resume continues).
pid_t WriterOf(std::string_view name) {
  name.remove_suffix(kPartial.size());
  const auto dot = name.rfind('.'), dash = name.rfind('-');
  if (dot == std::string_view::npos || dash == std::string_view::npos || dash < dot ||
      name.size() - dash - 1 != 8 ||
      name.find_first_not_of("0123456789abcdef", dash + 1) != std::string_view::npos)
    return 0;
  pid_t pid = 0;
  const auto [end, ec] = std::from_chars(name.data() + dot + 1, name.data() + dash, pid);
  return ec == std::errc() && end == name.data() + dash ? pid : 0;
}

// The folder as an absolute path without "." or "..", nor a trailing separator.
std::filesystem::path Absolute(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::path p = std::filesystem::absolute(dir, ec).lexically_normal();
  return p.has_filename() ? p : p.parent_path();
}

bool Alive(pid_t pid) { return pid > 0 && (::kill(pid, 0) == 0 || errno == EPERM); }

// A killed run's temporaries: truncated tables of tens of megabytes that nothing will finish.
void RemoveLeftovers(const std::filesystem::path& dir, const std::vector<std::string>& keep) {
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.size() <= kPartial.size() || !name.ends_with(kPartial) || !e.is_regular_file(ec) ||
        std::find(keep.begin(), keep.end(), name) != keep.end())
      continue;
    const pid_t writer = WriterOf(name);
    if (writer == 0) continue;                            // not a temporary of ours
    if (writer != ::getpid() && Alive(writer)) continue;  // another command's file, being written
    std::filesystem::remove(e.path(), ec);
  }
}

std::string Holder(int fd) {
  char text[256] = {};
  const ssize_t n = ::pread(fd, text, sizeof text - 1, 0);
  std::string holder(text, n > 0 ? static_cast<std::size_t>(n) : 0);
  while (!holder.empty() && holder.back() == '\n') holder.pop_back();
  return holder.empty() ? "another hydroservo" : holder;
}

}  // namespace

OutputFolder::OutputFolder(const std::filesystem::path& dir, std::string_view command,
                           const std::vector<std::string>& keep)
    : dir_(dir) {
  std::error_code ec;
  for (std::filesystem::path p = Absolute(dir);
       p != p.parent_path() && !std::filesystem::exists(p, ec); p = p.parent_path())
    created_ = p;
  CreateOutputFolder(dir);
  const std::filesystem::path lock = dir / kOutputFolderLock;
  lock_fd_ = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
  if (lock_fd_ < 0)
    throw std::runtime_error(
        fmt::format("{}: cannot lock the output folder ({})", dir.string(), std::strerror(errno)));
  if (::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    const std::string holder = Holder(lock_fd_);
    ::close(lock_fd_);
    lock_fd_ = -1;
    if (error == EWOULDBLOCK)
      throw std::runtime_error(fmt::format(
          "{}: the output folder is in use by {}: wait for it to end, or give another --out",
          dir.string(), holder));
    throw std::runtime_error(
        fmt::format("{}: cannot lock the output folder ({})", dir.string(), std::strerror(error)));
  }
  const std::string holder = fmt::format("hydroservo {} (process {})\n", command, ::getpid());
  if (::ftruncate(lock_fd_, 0) != 0 ||
      ::pwrite(lock_fd_, holder.data(), holder.size(), 0) != static_cast<ssize_t>(holder.size())) {
    const std::string reason = std::strerror(errno);
    ::close(lock_fd_);
    throw std::runtime_error(
        fmt::format("{}: cannot lock the output folder ({})", dir.string(), reason));
  }
  RemoveLeftovers(dir, keep);
}

OutputFolder::~OutputFolder() {
  std::error_code ec;
  bool empty = !created_.empty();
  for (const auto& e : std::filesystem::directory_iterator(dir_, ec))
    if (e.path().filename() != kOutputFolderLock) empty = false;
  if (empty && !ec) std::filesystem::remove(dir_ / kOutputFolderLock, ec);
  ::close(lock_fd_);
  if (!empty || ec) return;
  // The folder, then each parent made for it, up to the outermost: none holds anything else.
  std::filesystem::path p = Absolute(dir_);
  while (std::filesystem::remove(p, ec) && p != created_) p = p.parent_path();
}

}  // namespace hydroservo
