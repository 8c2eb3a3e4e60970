#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "io/sha256.h"

namespace hydroservo {

/// A file written whole or not at all. A regular file (or a new one) is written under a unique
/// temporary name beside it, `NAME.PID-XXXXXXXX.partial`, created exclusively with the old file's
/// mode, and renamed over it by Commit(), so a reader (or a previous good result) never sees it
/// half-written and two processes never share a temporary. A symbolic link is followed: its target
/// is replaced and the link stays. A character device (/dev/null, a terminal) or a FIFO is written
/// in place, as is a /proc/self/fd link (/dev/stdout), appending, since it cannot be renamed over.
/// Until Commit(), the destructor removes the temporary.
class AtomicFile {
 public:
  /// @throws std::runtime_error naming the path and the system's reason when it is a folder, a
  /// block device or a socket, or the temporary cannot be created.
  explicit AtomicFile(const std::filesystem::path& path);
  /// Continues the temporary `temporary` (a fixed name, which the caller's hold on the folder
  /// makes safe: io/output_folder.h) from its first `keep_bytes` bytes, cutting what follows:
  /// an interrupted table's complete rows (sweep --resume). A new temporary for keep_bytes = 0.
  /// @throws std::runtime_error as above, or when the path is written in place.
  AtomicFile(const std::filesystem::path& path, const std::filesystem::path& temporary,
             long long keep_bytes);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  /// Buffers `text`, writing it out once the buffer is large.
  /// @throws std::runtime_error naming the path and the reason (no space left, ...).
  void Write(std::string_view text);
  /// Writes the buffer out, so that a run stopped later leaves these bytes in the temporary.
  void Flush();
  /// Writes the rest, closes, and renames the temporary over the path: Finish() and Replace().
  /// @throws std::runtime_error naming the path and the reason.
  void Commit();
  /// Writes the rest, syncs it to the disk (fsync) and closes: every byte is stored, the path not
  /// yet replaced (a run's files are all finished before any is replaced: io/run_manifest.h).
  /// @throws std::runtime_error naming the path and the reason (no space left, ...).
  void Finish();
  /// Renames the finished temporary over the path. The rename is durable once the folder is
  /// synced (SyncFolder(folder())).
  /// @throws std::runtime_error naming the path and the reason.
  void Replace();
  /// The folder whose entry Replace() changes; empty when the path is written in place.
  std::filesystem::path folder() const;

  /// After Finish() (after Flush(): so far): the bytes written and their SHA-256 (64 hex digits).
  long long bytes() const { return bytes_; }
  const std::string& sha256() const { return sha256_; }
  /// After Flush(): the SHA-256 of the bytes written out so far (bytes() of them).
  std::string sha256_so_far() const { return digest_.HexSoFar(); }

  /// Where the bytes go until Commit(): the temporary, or the path itself when written in place.
  const std::filesystem::path& temporary() const { return temporary_; }

 private:
  std::filesystem::path path_;       // as the caller named it, for messages
  std::filesystem::path target_;     // the file replaced: the path, or its link's target
  std::filesystem::path temporary_;  // target_ itself when written in place
  bool in_place_ = false;
  int fd_ = -1;
  std::string buffer_;
  Sha256 digest_;
  long long bytes_ = 0;
  std::string sha256_;
};

/// Whether AtomicFile writes `path` in place (a character device, a FIFO, an open descriptor such
/// as /dev/stdout) rather than under a temporary renamed over it.
/// @throws std::runtime_error as AtomicFile's constructor for a folder, a block device or a socket.
bool WrittenInPlace(const std::filesystem::path& path);

/// Syncs the folder `dir` to the disk (fsync), so that the renames in it survive a power cut;
/// nothing for an empty path.
/// @throws std::runtime_error naming the folder and the reason.
void SyncFolder(const std::filesystem::path& dir);

/// Writes `contents` to `path` whole or not at all (AtomicFile), durably: the file, then its folder
/// synced to the disk.
/// @throws std::runtime_error naming the path and the reason when it cannot be written.
void WriteFileAtomically(const std::filesystem::path& path, const std::string& contents);

/// Creates a folder named as AtomicFile's temporaries, `BESIDE.PID-XXXXXXXX.partial`, exclusively,
/// so that the next run into its folder removes it if this process dies (io/output_folder.h).
/// @throws std::runtime_error naming the folder and the reason.
std::filesystem::path CreateTemporaryFolder(const std::filesystem::path& beside);

/// Creates the folder `dir` (and its parents) unless it exists.
/// @throws std::runtime_error naming the folder and the reason when it cannot be made or is a file.
void CreateOutputFolder(const std::filesystem::path& dir);

}  // namespace hydroservo
