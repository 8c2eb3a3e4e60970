#include "io/output_folder.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <stdexcept>
#include <system_error>
#include <thread>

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

std::string Holder(int fd) {
  char text[256] = {};
  const ssize_t n = ::pread(fd, text, sizeof text - 1, 0);
  std::string holder(text, n > 0 ? static_cast<std::size_t>(n) : 0);
  while (!holder.empty() && holder.back() == '\n') holder.pop_back();
  return holder.empty() ? "another hydroservo" : holder;
}

// A killed run's temporaries: truncated tables of tens of megabytes that nothing will finish, and
// the figures' staging folders (report/render.h), named alike.
void RemoveLeftovers(const std::filesystem::path& dir, const std::vector<std::string>& keep) {
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    const bool folder = e.is_directory(ec) && !e.is_symlink(ec);
    if (name.size() <= kPartial.size() || !name.ends_with(kPartial) ||
        !(folder || e.is_regular_file(ec)) ||
        std::find(keep.begin(), keep.end(), name) != keep.end())
      continue;
    const pid_t writer = WriterOf(name);
    if (writer == 0) continue;                            // not a temporary of ours
    if (writer != ::getpid() && Alive(writer)) continue;  // another command's file, being written
    std::filesystem::remove_all(e.path(), ec);
  }
}

// The lock file as TakeLock leaves it: held; in use by another run, `holder` saying which; or not
// lockable, `error` the reason, its descriptor kept so that a folder made for the run goes with it.
struct LockFile {
  int fd = -1;
  bool held = false, in_use = false;
  int error = 0;
  std::string holder;
};

// A lock taken on a file another holder unlinked as it let go (~OutputFolder) guards nothing: the
// next run would create a new one and hold it too; so the path must still name the file locked.
LockFile TakeLock(const std::filesystem::path& lock) {
  for (;;) {
    LockFile l;
    l.fd = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
    if (l.fd < 0) {
      l.error = errno;
      return l;
    }
    if (::flock(l.fd, LOCK_EX | LOCK_NB) != 0) {
      l.error = errno;
      if (l.error == EWOULDBLOCK) {
        l.in_use = true;
        l.holder = Holder(l.fd);
        ::close(l.fd);
        l.fd = -1;
      }
      return l;
    }
    struct stat held {
    }, named{};
    l.held = ::fstat(l.fd, &held) == 0 && ::stat(lock.c_str(), &named) == 0 &&
             held.st_dev == named.st_dev && held.st_ino == named.st_ino;
    if (l.held) return l;
    ::close(l.fd);  // unlinked under us: take the file that is there now
  }
}

}  // namespace

OutputFolder::OutputFolder(const std::filesystem::path& dir, std::string_view command,
                           const std::vector<std::string>& keep, std::chrono::milliseconds wait)
    : dir_(dir) {
  std::error_code ec;
  for (std::filesystem::path p = Absolute(dir);
       p != p.parent_path() && !std::filesystem::exists(p, ec); p = p.parent_path())
    created_ = p;
  CreateOutputFolder(dir);
  try {
    Lock(command, wait);
    RemoveLeftovers(dir, keep);
  } catch (...) {
    Release();  // a folder made for a run that could not start is not left behind
    throw;
  }
}

void OutputFolder::Lock(std::string_view command, std::chrono::milliseconds wait) {
  const auto deadline = std::chrono::steady_clock::now() + wait;
  LockFile l = TakeLock(dir_ / kOutputFolderLock);
  while (l.in_use && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    l = TakeLock(dir_ / kOutputFolderLock);
  }
  if (l.in_use)
    throw std::runtime_error(fmt::format(
        "{}: the output folder is in use by {}: wait for it to end, or give another --out",
        dir_.string(), l.holder));
  lock_fd_ = l.fd;  // not another run's: removed with a folder made for this one
  if (!l.held)
    throw std::runtime_error(fmt::format("{}: cannot lock the output folder ({})", dir_.string(),
                                         std::strerror(l.error)));
  const std::string text = fmt::format("hydroservo {} (process {})\n", command, ::getpid());
  if (::ftruncate(lock_fd_, 0) != 0 ||
      ::pwrite(lock_fd_, text.data(), text.size(), 0) != static_cast<ssize_t>(text.size()))
    throw std::runtime_error(
        fmt::format("{}: cannot lock the output folder ({})", dir_.string(), std::strerror(errno)));
}

OutputFolder::~OutputFolder() { Release(); }

void OutputFolder::Release() noexcept {
  std::error_code ec;
  // Unlinked while still held, then closed: a run that opened it meanwhile finds it unlinked once
  // it holds it (TakeLock) and takes a new one, so there is never a second holder, and no lock is
  // left among the user's files. (Or a file that could not be locked at all, which no other run
  // holds either.)
  if (lock_fd_ >= 0) {
    std::filesystem::remove(dir_ / kOutputFolderLock, ec);
    ::close(lock_fd_);
    lock_fd_ = -1;
  }
  if (created_.empty() || !std::filesystem::is_empty(dir_, ec) || ec) return;
  // The folder, then each parent made for it, up to the outermost: none holds anything else.
  std::filesystem::path p = Absolute(dir_);
  while (std::filesystem::remove(p, ec) && p != created_) p = p.parent_path();
}

}  // namespace hydroservo
