#pragma once
// A run's files committed as a whole: each written in full under a temporary name first, then all
// renamed into place, and last a manifest naming each with its size and SHA-256 and the run's
// identity. Readers check a file against its folder's manifest, so that a pair of files from two
// runs (a kill between two renames) or an edited file is refused, not read as one run's.

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/atomic_file.h"

namespace hydroservo {

/// The manifest's file name inside a run's folder.
inline constexpr const char* kRunManifest = ".hydroservo-manifest.json";

/// The files of one run into one folder (which the caller holds: io/output_folder.h).
class RunFiles {
 public:
  explicit RunFiles(std::filesystem::path dir) : dir_(std::move(dir)) {}
  /// A file of the run, written under a temporary name until Commit().
  /// @throws std::runtime_error as AtomicFile's constructor.
  AtomicFile& Add(const std::string& name);
  /// A file of the run already open (a continued temporary: AtomicFile's second constructor).
  AtomicFile& Add(const std::string& name, std::unique_ptr<AtomicFile> file);
  /// Finishes every file (a full disk is found here, before anything is replaced), marks the
  /// manifest incomplete, renames each file into place, then writes the manifest: each file's
  /// name, bytes and SHA-256, and `identity` (what made the run: command, scenario, options).
  /// @throws std::runtime_error naming the file and the reason.
  void Commit(const nlohmann::ordered_json& identity);

 private:
  std::filesystem::path dir_;
  std::vector<std::pair<std::string, std::unique_ptr<AtomicFile>>> files_;
};

/// Checks `file` against the manifest of its folder: nothing when the folder has none (a file not
/// written by hydroservo) or the manifest does not name it.
/// @throws std::invalid_argument naming the file when the manifest says its run did not finish
/// committing, or the file's size or SHA-256 differ from the manifest's.
void CheckRunFile(const std::filesystem::path& file);

}  // namespace hydroservo
