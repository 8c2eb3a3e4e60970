#include "io/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <random>
#include <stdexcept>
#include <system_error>

#include <fmt/format.h>

namespace hydroservo {
namespace {

// Links followed before giving up, as the kernel's own limit for a path's lookups.
constexpr int kMaxLinkHops = 40;
// The buffer written out at once: large enough that a system call per row costs nothing.
constexpr std::size_t kBufferBytes = std::size_t{1} << 20;

std::runtime_error Failure(const std::filesystem::path& path, std::string_view what) {
  return std::runtime_error(
      fmt::format("{}: cannot {} ({})", path.string(), what, std::strerror(errno)));
}

struct Target {
  std::filesystem::path path;
  bool in_place = false;
  bool exists = false;
  mode_t mode = 0;
};

// A link in /proc (/proc/self/fd/1, or /dev/fd/5 and /dev/stdout, whose folders lead there)
// names an open file: a pipe, a terminal, the shell's redirection.
bool NamesAnOpenFile(const std::filesystem::path& link) {
  std::error_code ec;
  const std::string folder = std::filesystem::canonical(link.parent_path(), ec).string();
  return link.string().starts_with("/proc/") || (!ec && folder.starts_with("/proc/"));
}

// What writing `path` replaces: a regular file (or a new one) at the end of its links, or a
// device or FIFO written in place.
Target Resolve(const std::filesystem::path& path) {
  std::filesystem::path p = path;
  for (int hop = 0; hop < kMaxLinkHops; ++hop) {
    struct stat st {};
    if (::lstat(p.c_str(), &st) != 0) {
      if (errno == ENOENT) return {p, false, false, 0};
      throw Failure(path, "look up the file");
    }
    if (S_ISLNK(st.st_mode)) {
      // Write into an open file, never rename over the file behind it.
      if (NamesAnOpenFile(p)) return {p, true, true, 0};
      std::error_code ec;
      const std::filesystem::path link = std::filesystem::read_symlink(p, ec);
      if (ec)
        throw std::runtime_error(
            fmt::format("{}: cannot read the link ({})", path.string(), ec.message()));
      p = link.is_absolute() ? link : p.parent_path() / link;
      continue;
    }
    if (S_ISREG(st.st_mode)) return {p, false, true, st.st_mode & 07777};
    if (S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode)) return {p, true, true, 0};
    throw std::runtime_error(fmt::format(
        "{}: is {}: give a file, a link to one, a character device or a FIFO", path.string(),
        S_ISDIR(st.st_mode)   ? "a folder"
        : S_ISBLK(st.st_mode) ? "a block device"
                              : "a socket"));
  }
  throw std::runtime_error(
      fmt::format("{}: more than {} links in a row (a loop?)", path.string(), kMaxLinkHops));
}

std::filesystem::path FolderOf(const std::filesystem::path& file) {
  return file.has_parent_path() ? file.parent_path() : std::filesystem::path(".");
}

// TARGET.PID-XXXXXXXX.partial: the writer's process, so that the next run into the folder knows a
// dead one's leftover (io/output_folder.h).
std::filesystem::path TemporaryName(const std::filesystem::path& target,
                                    std::random_device& entropy) {
  std::filesystem::path temporary = target;
  temporary += fmt::format(".{}-{:08x}.partial", ::getpid(), entropy());
  return temporary;
}

// Created exclusively, so that two processes (or two files of one) never share a temporary.
int CreateTemporary(const std::filesystem::path& target, std::filesystem::path& temporary) {
  std::random_device entropy;
  for (;;) {
    temporary = TemporaryName(target, entropy);
    const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0 || errno != EEXIST) return fd;
  }
}

}  // namespace

AtomicFile::AtomicFile(const std::filesystem::path& path) : path_(path) {
  const Target t = Resolve(path);
  target_ = t.path;
  in_place_ = t.in_place;
  if (in_place_) {
    temporary_ = target_;
    fd_ = ::open(target_.c_str(), O_WRONLY | O_APPEND | O_NOCTTY | O_CLOEXEC);
    if (fd_ < 0) throw Failure(path_, "open the file");
    return;
  }
  fd_ = CreateTemporary(target_, temporary_);
  if (fd_ < 0) throw Failure(path_, "create a temporary file beside it");
  // The old file's mode, not the umask's: a private file stays private.
  if (t.exists && ::fchmod(fd_, t.mode) != 0) {
    const std::runtime_error e = Failure(path_, "keep the file's mode");
    ::close(fd_);
    ::unlink(temporary_.c_str());
    throw e;
  }
}

AtomicFile::AtomicFile(const std::filesystem::path& path, const std::filesystem::path& temporary,
                       long long keep_bytes)
    : path_(path), temporary_(temporary) {
  const Target t = Resolve(path);
  target_ = t.path;
  if (t.in_place)
    throw std::runtime_error(fmt::format(
        "{}: a device or FIFO cannot hold a table to continue: give a file", path.string()));
  fd_ = ::open(temporary_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
  if (fd_ < 0) throw Failure(temporary_, "open the temporary file");
  // The kept bytes count in the file's size and checksum as if written now.
  std::string kept(static_cast<std::size_t>(keep_bytes), '\0');
  if (::pread(fd_, kept.data(), kept.size(), 0) != static_cast<ssize_t>(kept.size()) ||
      ::ftruncate(fd_, keep_bytes) != 0 || ::lseek(fd_, 0, SEEK_END) != keep_bytes ||
      (t.exists && ::fchmod(fd_, t.mode) != 0)) {
    const std::runtime_error e = Failure(temporary_, "continue the temporary file");
    ::close(fd_);  // no destructor runs for a constructor that throws
    throw e;
  }
  digest_.Update(kept);
  bytes_ = keep_bytes;
}

AtomicFile::~AtomicFile() {
  if (fd_ >= 0) ::close(fd_);
  if (!in_place_ && !temporary_.empty()) ::unlink(temporary_.c_str());
}

void AtomicFile::Write(std::string_view text) {
  buffer_.append(text);
  if (buffer_.size() >= kBufferBytes) Flush();
}

void AtomicFile::Flush() {
  digest_.Update(buffer_);
  bytes_ += static_cast<long long>(buffer_.size());
  std::size_t done = 0;
  while (done < buffer_.size()) {
    const ssize_t n = ::write(fd_, buffer_.data() + done, buffer_.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw Failure(path_, "write the file");
    done += static_cast<std::size_t>(n);
  }
  buffer_.clear();
}

void AtomicFile::Commit() {
  Finish();
  Replace();
}

void AtomicFile::Finish() {
  Flush();
  sha256_ = digest_.Hex();
  const int fd = fd_;
  fd_ = -1;
  // On the disk before the rename makes it the file: else a power cut after the rename can leave
  // the new name on an empty or partial file (ext4's delayed allocation, XFS).
  const bool synced = in_place_ || ::fsync(fd) == 0;
  if (!synced) {
    const std::runtime_error e = Failure(path_, "write the file to the disk");
    ::close(fd);
    throw e;
  }
  if (::close(fd) != 0) throw Failure(path_, "write the file");
}

void AtomicFile::Replace() {
  if (in_place_) return;
  if (::rename(temporary_.c_str(), target_.c_str()) != 0) throw Failure(path_, "replace the file");
  temporary_.clear();
}

std::filesystem::path AtomicFile::folder() const {
  return in_place_ ? std::filesystem::path() : FolderOf(target_);
}

void SyncFolder(const std::filesystem::path& dir) {
  if (dir.empty()) return;
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) throw Failure(dir, "open the folder to write its entries to the disk");
  // EINVAL: a file system that keeps no folder to sync (a pseudo file system).
  if (::fsync(fd) != 0 && errno != EINVAL) {
    const std::runtime_error e = Failure(dir, "write the folder's entries to the disk");
    ::close(fd);
    throw e;
  }
  ::close(fd);
}

void WriteFileAtomically(const std::filesystem::path& path, const std::string& contents) {
  AtomicFile file(path);
  file.Write(contents);
  file.Commit();
  SyncFolder(file.folder());
}

bool WrittenInPlace(const std::filesystem::path& path) { return Resolve(path).in_place; }

std::filesystem::path CreateTemporaryFolder(const std::filesystem::path& beside) {
  std::random_device entropy;
  for (;;) {
    std::filesystem::path folder = TemporaryName(beside, entropy);
    if (::mkdir(folder.c_str(), 0777) == 0) return folder;
    if (errno != EEXIST) throw Failure(folder, "create a temporary folder");
  }
}

void CreateOutputFolder(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw std::runtime_error(fmt::format("{}: cannot create the output folder ({})", dir.string(),
                                         ec ? ec.message() : "a file of that name is in the way"));
}

}  // namespace hydroservo
