#include "io/run_manifest.h"

#include <algorithm>
#include <set>
#include <stdexcept>
#include <system_error>

#include <fmt/format.h>

#include "io/whole_file.h"

namespace hydroservo {
namespace {

using Json = nlohmann::ordered_json;

// The runs and file entries a folder's manifest holds, each entry's "run" an index into the runs.
// A manifest of one run (no "runs") lists its files under its "identity".
struct Ledger {
  Json runs = Json::array();
  Json files = Json::array();
};

// What the folder's manifest keeps: nothing when there is none or it is damaged (the commit about
// to happen writes a sound one); of a commit that stopped half-way, the entries it kept.
Ledger ReadLedger(const std::filesystem::path& dir) {
  Ledger l;
  std::error_code ec;
  if (!std::filesystem::exists(dir / kRunManifest, ec)) return l;
  try {
    const Json j = Json::parse(ReadWholeFile(dir / kRunManifest));
    const bool complete = j.at("complete").get<bool>();
    if (!complete && !j.contains("committing")) return l;  // no entry is known to be sound
    l.runs = j.contains("runs") ? j.at("runs") : Json::array({j.at("identity")});
    for (Json f : j.at("files")) {
      if (!f.contains("run")) f["run"] = 0;
      f.at("name").get<std::string>();
      if (f.at("run").get<std::size_t>() >= l.runs.size()) return {};
      l.files.push_back(std::move(f));
    }
  } catch (const std::exception&) {
    return {};
  }
  return l;
}

// The entries of files this commit leaves alone and that are still there, their runs renumbered
// to the ones they name.
Ledger Kept(const Ledger& old, const std::filesystem::path& dir,
            const std::set<std::string>& touched) {
  Ledger kept;
  std::vector<long> renumbered(old.runs.size(), -1);
  for (Json f : old.files) {
    const std::string name = f.at("name").get<std::string>();
    std::error_code ec;
    if (touched.count(name) ||
        !std::filesystem::exists(std::filesystem::symlink_status(dir / name, ec)))
      continue;
    long& run = renumbered[f.at("run").get<std::size_t>()];
    if (run < 0) {
      run = static_cast<long>(kept.runs.size());
      kept.runs.push_back(old.runs[f.at("run").get<std::size_t>()]);
    }
    f["run"] = run;
    kept.files.push_back(std::move(f));
  }
  return kept;
}

std::string Manifest(bool complete, const Json* identity, const Json* committing, const Ledger& l) {
  Json j{{"complete", complete}};
  if (identity) j["identity"] = *identity;
  if (committing) j["committing"] = *committing;
  j["runs"] = l.runs;
  j["files"] = l.files;
  return j.dump(2) + "\n";
}

}  // namespace

AtomicFile& RunFiles::Add(const std::string& name) {
  return Add(name, std::make_unique<AtomicFile>(dir_ / name));
}

AtomicFile& RunFiles::Add(const std::string& name, std::unique_ptr<AtomicFile> file) {
  files_.emplace_back(name, std::move(file));
  return *files_.back().second;
}

void RunFiles::Remove(const std::string& name) { removed_.push_back(name); }

void RunFiles::Commit(const nlohmann::ordered_json& identity) {
  std::set<std::string> touched(removed_.begin(), removed_.end());
  Json committing = Json::array();
  for (auto& [name, file] : files_) {
    file->Finish();
    touched.insert(name);
  }
  for (const std::string& name : touched) committing.push_back(name);
  Ledger ledger = Kept(ReadLedger(dir_), dir_, touched);
  // Between the renames the folder holds files of two runs: a manifest saying which first.
  WriteFileAtomically(dir_ / kRunManifest, Manifest(false, nullptr, &committing, ledger));
  std::set<std::filesystem::path> folders{dir_};
  for (auto& [name, file] : files_) {
    file->Replace();
    if (const std::filesystem::path f = file->folder(); !f.empty()) folders.insert(f);
  }
  std::error_code ec;
  for (const std::string& name : removed_) std::filesystem::remove(dir_ / name, ec);
  for (const std::filesystem::path& f : folders) SyncFolder(f);
  // The same run again (plot after plot) is one run of the ledger.
  auto run = std::find(ledger.runs.begin(), ledger.runs.end(), identity);
  if (run == ledger.runs.end()) {
    ledger.runs.push_back(identity);
    run = ledger.runs.end() - 1;
  }
  const long index = run - ledger.runs.begin();
  for (auto& [name, file] : files_)
    ledger.files.push_back(
        {{"name", name}, {"bytes", file->bytes()}, {"sha256", file->sha256()}, {"run", index}});
  WriteFileAtomically(dir_ / kRunManifest, Manifest(true, &identity, nullptr, ledger));
}

RunFileCheck::RunFileCheck(const std::filesystem::path& file)
    : file_(file), manifest_(file.parent_path() / kRunManifest) {
  std::error_code ec;
  if (!std::filesystem::exists(manifest_, ec)) return;
  const std::string name = file.filename().string();
  try {
    const Json j = Json::parse(ReadWholeFile(manifest_));
    if (!j.at("complete").get<bool>()) {
      const bool stopped = !j.contains("committing") ||
                           std::find(j.at("committing").begin(), j.at("committing").end(), name) !=
                               j.at("committing").end();
      if (stopped)
        throw std::invalid_argument(fmt::format(
            "{}: its run stopped while committing its files ({} says incomplete): the folder may "
            "hold files of two runs; run it again",
            file.string(), manifest_.string()));
    }
    for (const auto& f : j.at("files")) {
      if (f.at("name").get<std::string>() != name) continue;
      listed_ = true;
      listed_bytes_ = f.at("bytes").get<long long>();
      listed_sha256_ = f.at("sha256").get<std::string>();
    }
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(
        fmt::format("{}: not a run manifest ({}); remove it to read the folder's files as they "
                    "are",
                    manifest_.string(), e.what()));
  }
}

void RunFileCheck::Update(std::string_view bytes) {
  if (!listed_) return;
  digest_.Update(bytes);
  bytes_ += static_cast<long long>(bytes.size());
}

void RunFileCheck::Finish() {
  if (!listed_) return;
  listed_ = false;  // checked: a reader that looks past the end again is not refused
  const std::string sha = digest_.Hex();
  if (bytes_ != listed_bytes_ || sha != listed_sha256_)
    throw std::invalid_argument(fmt::format(
        "{}: {} bytes and SHA-256 {}, not the {} bytes and {} its run wrote ({}): edited, "
        "damaged or of another run; run it again (or remove the manifest to read it as it is)",
        file_.string(), bytes_, sha.substr(0, 12), listed_bytes_, listed_sha256_.substr(0, 12),
        manifest_.string()));
}

void CheckRunBytes(const std::filesystem::path& file, std::string_view bytes) {
  RunFileCheck check(file);
  check.Update(bytes);
  check.Finish();
}

std::string ReadRunFile(const std::filesystem::path& file) {
  RunFileCheck check(file);
  const std::string bytes = ReadWholeFile(file);
  check.Update(bytes);
  check.Finish();
  return bytes;
}

}  // namespace hydroservo
