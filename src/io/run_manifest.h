#pragma once
// A folder's outputs committed as a whole: each file written in full under a temporary name first,
// then all renamed into place, and last a manifest naming each with its size and SHA-256 and the
// run that wrote it. Readers check the bytes they parse against the manifest, so that a pair of
// files from two runs (a kill between two renames) or an edited file is refused, not read as one
// run's.
//
// The manifest is the folder's ledger, not one run's: a command that writes into a folder holding
// another's files (plot's figures beside simulate's signals, a simulate into a sweep's folder)
// replaces the entries of the files it rewrites and keeps the others', each with the identity of
// the run that wrote it. As in a Simscape or Hopsan session, results gather in a folder and a
// newer result of the same name replaces the older; refusing the second command would break the
// everyday `simulate --out DIR` then `plot DIR`, and dropping the first's entries (as one manifest
// per run would) would leave its files unprotected. A file the manifest does not list (one the
// user put there) is read as it is.

#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/atomic_file.h"
#include "io/sha256.h"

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
  /// A file of an earlier run that this run's result makes stale (a figure it does not draw
  /// again): removed, and its entry dropped, by Commit().
  void Remove(const std::string& name);
  const std::filesystem::path& dir() const { return dir_; }
  /// Finishes every file (a full disk is found here, before anything is replaced; each synced to
  /// the disk), marks the manifest as committing these files, renames each into place, syncs the
  /// folder, then writes the manifest: each file's name, bytes, SHA-256 and run, `identity` (what
  /// made the run: command, scenario, options) among the runs, the other files' entries kept.
  /// @throws std::runtime_error naming the file and the reason.
  void Commit(const nlohmann::ordered_json& identity);

 private:
  std::filesystem::path dir_;
  std::vector<std::pair<std::string, std::unique_ptr<AtomicFile>>> files_;
  std::vector<std::string> removed_;
};

/// The check of one file's bytes, as they are read, against its folder's manifest: the bytes
/// parsed are the bytes checked, with no second read between.
class RunFileCheck {
 public:
  /// @throws std::invalid_argument naming the file when the manifest says its run stopped while
  /// committing it, or the manifest is not one.
  explicit RunFileCheck(const std::filesystem::path& file);
  RunFileCheck(const RunFileCheck&) = delete;
  RunFileCheck& operator=(const RunFileCheck&) = delete;
  /// The next bytes of the file, in order.
  void Update(std::string_view bytes);
  /// After the last byte. Nothing when the folder has no manifest or it does not list the file,
  /// nor when called again.
  /// @throws std::invalid_argument naming the file when its size or SHA-256 differ from the
  /// manifest's.
  void Finish();

 private:
  std::filesystem::path file_, manifest_;
  bool listed_ = false;
  long long bytes_ = 0, listed_bytes_ = 0;
  std::string listed_sha256_;
  Sha256 digest_;
};

/// `bytes`, the whole of `file` as read, checked against its folder's manifest (RunFileCheck).
/// @throws std::invalid_argument as RunFileCheck.
void CheckRunBytes(const std::filesystem::path& file, std::string_view bytes);

/// The whole of a file, with no read error, checked against its folder's manifest.
/// @throws std::invalid_argument naming the file when it cannot be opened or read, or as
/// RunFileCheck.
std::string ReadRunFile(const std::filesystem::path& file);

}  // namespace hydroservo
