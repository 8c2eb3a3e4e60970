#pragma once
// A file's bytes, read whole, with every error said: the one reader of whole files.

#include <filesystem>
#include <string>

namespace hydroservo {

/// The bytes of the file at `path`.
/// @throws std::invalid_argument "PATH: cannot open the file (REASON)" or "PATH: cannot read the
/// file (REASON)", REASON the system's ("No such file or directory", "Is a directory", ...).
std::string ReadWholeFile(const std::filesystem::path& path);

}  // namespace hydroservo
