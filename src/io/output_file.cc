#include "io/output_file.h"

#include <system_error>

#include <fmt/format.h>

#include "io/atomic_file.h"
#include "io/run_manifest.h"

namespace hydroservo {

OutputFile::OutputFile(const std::filesystem::path& path, std::string_view command)
    : path_(path), command_(command) {
  std::error_code ec;
  // A folder where the file should be is refused by Commit(), naming it, after the work it ends.
  if (!std::filesystem::is_directory(path, ec) && WrittenInPlace(path)) return;
  const std::filesystem::path dir =
      path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  // A file's folder is the user's to make: a typo in it is not made into a folder.
  if (!std::filesystem::is_directory(dir, ec))
    throw std::runtime_error(
        fmt::format("{}: the folder {} does not exist", path.string(), dir.string()));
  const OutputFolder probe(dir, command, {}, kFileCommitWait);  // writable, before the work
  dir_ = dir;
}

void OutputFile::Commit(std::string_view contents, const nlohmann::ordered_json& identity) {
  if (dir_.empty()) {
    AtomicFile file(path_);
    file.Write(contents);
    file.Commit();
    return;
  }
  const OutputFolder folder(dir_, command_, {}, kFileCommitWait);
  RunFiles files(folder.dir());
  files.Add(path_.filename().string()).Write(contents);
  files.Commit(identity);
}

}  // namespace hydroservo
