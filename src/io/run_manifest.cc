#include "io/run_manifest.h"

#include <fstream>
#include <stdexcept>

#include <fmt/format.h>

#include "io/sha256.h"

namespace hydroservo {

AtomicFile& RunFiles::Add(const std::string& name) {
  return Add(name, std::make_unique<AtomicFile>(dir_ / name));
}

AtomicFile& RunFiles::Add(const std::string& name, std::unique_ptr<AtomicFile> file) {
  files_.emplace_back(name, std::move(file));
  return *files_.back().second;
}

void RunFiles::Commit(const nlohmann::ordered_json& identity) {
  nlohmann::ordered_json names = nlohmann::ordered_json::array();
  for (auto& [name, file] : files_) {
    file->Finish();
    names.push_back(name);
  }
  // Between the renames the folder holds files of two runs: a manifest saying so first.
  WriteFileAtomically(dir_ / kRunManifest,
                      nlohmann::ordered_json{{"complete", false}, {"files", names}}.dump(2) + "\n");
  nlohmann::ordered_json listed = nlohmann::ordered_json::array();
  for (auto& [name, file] : files_) {
    file->Replace();
    listed.push_back({{"name", name}, {"bytes", file->bytes()}, {"sha256", file->sha256()}});
  }
  WriteFileAtomically(
      dir_ / kRunManifest,
      nlohmann::ordered_json{{"complete", true}, {"identity", identity}, {"files", listed}}.dump(
          2) +
          "\n");
}

void CheckRunFile(const std::filesystem::path& file) {
  const std::filesystem::path manifest = file.parent_path() / kRunManifest;
  std::ifstream in(manifest);
  if (!in) return;
  nlohmann::ordered_json j;
  try {
    j = nlohmann::ordered_json::parse(in);
    const std::string name = file.filename().string();
    if (!j.at("complete").get<bool>())
      throw std::invalid_argument(fmt::format(
          "{}: its run stopped while committing its files ({} says incomplete): the folder may "
          "hold files of two runs; run it again",
          file.string(), manifest.string()));
    for (const auto& f : j.at("files")) {
      if (f.at("name").get<std::string>() != name) continue;
      long long bytes = 0;
      const std::string sha = Sha256OfFile(file, bytes);
      if (bytes != f.at("bytes").get<long long>() || sha != f.at("sha256").get<std::string>())
        throw std::invalid_argument(fmt::format(
            "{}: {} bytes and SHA-256 {}, not the {} bytes and {} its run wrote ({}): edited, "
            "damaged or of another run; run it again (or remove the manifest to read it as it is)",
            file.string(), bytes, sha.substr(0, 12), f.at("bytes").get<long long>(),
            f.at("sha256").get<std::string>().substr(0, 12), manifest.string()));
      return;
    }
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(
        fmt::format("{}: not a run manifest ({}); remove it to read the folder's files as they "
                    "are",
                    manifest.string(), e.what()));
  } catch (const std::runtime_error& e) {
    throw std::invalid_argument(e.what());
  }
}

}  // namespace hydroservo
