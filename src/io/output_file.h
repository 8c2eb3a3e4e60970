#pragma once
// An output named by its file (tune --out, --bode-file) written as a run's folder is: the folder
// held from before the work, the file committed with the folder's manifest.

#include <filesystem>
#include <optional>
#include <string_view>

#include <nlohmann/json.hpp>

#include "io/output_folder.h"

namespace hydroservo {

/// One output file of a command. Its folder is held (OutputFolder) from construction, so that a
/// folder that cannot be written, or one in use, is refused before the work; Commit() writes the
/// file whole (AtomicFile) and lists it in the folder's manifest (RunFiles). A character device, a
/// FIFO or an open descriptor (/dev/stdout) is written in place, with no lock and no manifest.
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
  std::filesystem::path path_;
  std::optional<OutputFolder> folder_;
};

}  // namespace hydroservo
