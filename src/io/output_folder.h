#pragma once
// The folder a run writes its files into, held by the run: two processes never write into one.

#include <chrono>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace hydroservo {

/// An output folder held for a run: created unless it exists, locked against a second hydroservo
/// writing into it at the same time (an flock(2) on DIR/.hydroservo-lock, which records the
/// holder's process id and command, released when the process ends however it ends, and removed
/// by the run as it lets go, so that no lock stays among the user's files), and swept of
/// the temporaries a killed run left (AtomicFile's NAME.PID-XXXXXXXX.partial only, files or the
/// figures' staging folders, not a live process's, never another program's *.partial).
class OutputFolder {
 public:
  /// @param command what a refused second run is told holds the folder ("sweep", ...).
  /// @throws std::runtime_error naming the folder and the process that holds it, or the reason it
  /// cannot be made or locked.
  /// @param keep temporaries the run continues (sweep --resume's table), not swept.
  /// @param wait how long a folder in use is waited for before it is refused: 0 for a run's
  /// folder (a second run into it is refused at once), a few seconds for one file's commit into
  /// a shared folder (io/output_file.h), which holds it for milliseconds.
  OutputFolder(const std::filesystem::path& dir, std::string_view command,
               const std::vector<std::string>& keep = {},
               std::chrono::milliseconds wait = std::chrono::milliseconds(0));
  /// Unlocks; a folder this run created and wrote nothing into is removed again, so that a run
  /// that fails writes nothing. (A constructor that fails does the same.)
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  const std::filesystem::path& dir() const { return dir_; }

 private:
  void Lock(std::string_view command, std::chrono::milliseconds wait);
  void Release() noexcept;

  std::filesystem::path dir_;
  /// The outermost folder this run created for dir_ (dir_ itself, or a parent it made with it);
  /// empty when dir_ existed.
  std::filesystem::path created_;
  int lock_fd_ = -1;
};

/// The lock's file name inside an output folder.
inline constexpr std::string_view kOutputFolderLock = ".hydroservo-lock";

}  // namespace hydroservo
