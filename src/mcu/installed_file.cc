#include "mcu/installed_file.h"

#include <dlfcn.h>

namespace hydroservo {

std::filesystem::path ThisCodesFile() {
  std::error_code error;
  Dl_info info{};
  // dladdr names the main program by its argv[0]: /proc/self/exe names it whole.
  if (dladdr(reinterpret_cast<void*>(&ThisCodesFile), &info) != 0 && info.dli_fname != nullptr &&
      std::filesystem::path(info.dli_fname).extension() == ".so") {
    const std::filesystem::path so = std::filesystem::canonical(info.dli_fname, error);
    if (!error) return so;
  }
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", error);
  return error ? std::filesystem::path() : exe;
}

std::optional<std::filesystem::path> InstalledBeside(const std::filesystem::path& binary,
                                                     const std::filesystem::path& relative) {
  std::error_code error;
  std::filesystem::path prefix = binary.parent_path();
  for (int up = 0; up < 5 && !prefix.empty(); ++up, prefix = prefix.parent_path()) {
    if (std::filesystem::is_regular_file(prefix / relative, error)) return prefix / relative;
    if (prefix == prefix.root_path()) break;
  }
  return std::nullopt;
}

}  // namespace hydroservo
