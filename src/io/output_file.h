#pragma once
// An output named by its file (tune --out, --bode-file) written as a run's folder is: the folder
// checked before the work, the file committed with the folder's manifest.

#include <chrono>
#include <filesystem>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "io/output_folder.h"

namespace hydroservo {

inline constexpr std::chrono::milliseconds kFileCommitWait{10000};

/// One output file of a command. Its folder is locked (OutputFolder) at construction, so that a
/// folder that cannot be written is refused before the work, and again for Commit(), which writes
/// the file whole (AtomicFile) and lists it in the folder's manifest (RunFiles). Neither holds it
/// through the work, and each waits up to kFileCommitWait for a folder in use: one file's commit
/// holds it for milliseconds, and two commands writing files into one folder (two `identify`
/// runs in the working folder, each with its identify_bode.csv) must both succeed. A character
/// device, a FIFO or an open descriptor (/dev/stdout) is written in place, with no lock and no
/// manifest.
class OutputFile {
 public:
  /// @param command what a refused second run is told holds the folder ("tune", ...).
  /// @throws std::runtime_error as OutputFolder, or naming the path when its folder does not exist
  /// (it is not made), or the path is a block device or a socket (a folder: by Commit()).
  OutputFile(const std::filesystem::path& path, std::string_view command);

  /// @param identity what made the file (command, scenario, options), for the manifest.
  /// @throws std::runtime_error naming the path and the reason.
  void Commit(std::string_view contents, const nlohmann::ordered_json& identity);

 private:
  std::filesystem::path path_, dir_;  ///< dir_ empty: written in place
  std::string command_;
};

}  // namespace hydroservo
