#pragma once
// A folder checked for writing before minutes of work that end by writing into it.

#include <filesystem>

namespace hydroservo {

/// Creates and removes a probe file in `dir` (as root, permission bits alone do not tell: a
/// read-only mount does).
/// @throws std::runtime_error "DIR: cannot write in the output folder (REASON)", REASON the
///         system's ("Read-only file system", "Permission denied", "No space left on device").
void CheckWritableFolder(const std::filesystem::path& dir);

}  // namespace hydroservo
