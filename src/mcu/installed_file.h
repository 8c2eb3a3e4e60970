#pragma once
// Where an installed hydroservo keeps its data: PREFIX/share/hydroservo beside PREFIX/bin (the
// CLI) or PREFIX/lib/python3.../hydroservo (the Python module), wherever PREFIX is (/usr for the
// .deb, /usr/local for cmake --install, a folder a package was unpacked into).

#include <filesystem>
#include <optional>

namespace hydroservo {

/// The file the running code was loaded from: the Python module's shared object when it runs
/// there, else the executable; empty when neither can be told.
std::filesystem::path ThisCodesFile();

/// PREFIX/`relative` for the nearest PREFIX among the folders above `binary` (at most five up:
/// PREFIX/lib/python3/dist-packages/hydroservo is four) where that file exists; nullopt where
/// none holds it (a build tree).
std::optional<std::filesystem::path> InstalledBeside(const std::filesystem::path& binary,
                                                     const std::filesystem::path& relative);

}  // namespace hydroservo
