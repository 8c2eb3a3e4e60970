#pragma once

#include <filesystem>
#include <string>

namespace hydroservo {

/// Writes `contents` to `path` through a temporary file beside it and a rename, so a reader (or a
/// previous good result) never sees a half-written file.
/// @throws std::runtime_error naming the path when it cannot be written.
void WriteFileAtomically(const std::filesystem::path& path, const std::string& contents);

}  // namespace hydroservo
