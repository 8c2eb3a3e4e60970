#include "io/sweep_manifest.h"

#include <limits>
#include <map>
#include <stdexcept>

#include <fmt/format.h>

#include "io/whole_file.h"

namespace hydroservo {

nlohmann::ordered_json ToJson(const SweepManifest& m) {
  return {{"identity", m.identity},
          {"shard", {{"index", m.shard_index}, {"count", m.shard_count}}},
          {"runs_total", m.runs_total},
          {"runs", m.runs},
          {"failed", m.failed}};
}

namespace {

// A whole number in [0, limit]: an edited count must not pass for a smaller one, nor a fraction for
// a whole number.
long Count(const nlohmann::ordered_json& j, const char* key, long limit, const std::string& path) {
  if (!j.at(key).is_number_integer() || j.at(key).get<long long>() < 0 ||
      j.at(key).get<long long>() > limit)
    throw std::invalid_argument(fmt::format("{}: \"{}\" = {} is not a whole number in 0..{}", path,
                                            key, j.at(key).dump(), limit));
  return static_cast<long>(j.at(key).get<long long>());
}

}  // namespace

SweepManifest ReadSweepManifest(const std::string& path) {
  std::string text;
  try {
    text = ReadWholeFile(path);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(fmt::format(
        "{}: each folder to merge needs the sweep.json that sweep --shard writes", e.what()));
  }
  return ParseSweepManifest(text, path);
}

SweepManifest ParseSweepManifest(std::string_view text, const std::string& path) {
  try {
    const nlohmann::ordered_json j = nlohmann::ordered_json::parse(text);
    SweepManifest m;
    m.identity = j.at("identity");
    constexpr long kInt = std::numeric_limits<int>::max();
    constexpr long kLong = std::numeric_limits<long>::max();
    m.shard_index = static_cast<int>(Count(j.at("shard"), "index", kInt, path));
    m.shard_count = static_cast<int>(Count(j.at("shard"), "count", kInt, path));
    m.runs_total = Count(j, "runs_total", kLong, path);
    m.runs = Count(j, "runs", kLong, path);
    m.failed = Count(j, "failed", kLong, path);
    if (!(1 <= m.shard_index && m.shard_index <= m.shard_count && 0 <= m.failed &&
          m.failed <= m.runs && 0 <= m.runs && m.runs <= m.runs_total))
      throw std::invalid_argument(fmt::format(
          "{}: shard {}/{} with {} run(s) of {}, {} failed breaks 1 <= index <= count and "
          "0 <= failed <= runs <= runs_total",
          path, m.shard_index, m.shard_count, m.runs, m.runs_total, m.failed));
    return m;
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(fmt::format("{}: not a sweep manifest ({})", path, e.what()));
  }
}

SweepManifest MergeSweepManifests(const std::vector<SweepManifest>& shards,
                                  const std::vector<std::string>& dirs) {
  if (shards.empty()) throw std::invalid_argument("--merge needs at least one shard folder");
  SweepManifest merged = shards.front();
  merged.shard_index = merged.shard_count = 1;
  merged.runs = merged.failed = 0;
  // The shards given, by index: a count read from a file sizes nothing.
  std::map<int, std::string> seen;
  for (std::size_t i = 0; i < shards.size(); ++i) {
    const SweepManifest& s = shards[i];
    if (s.identity != shards.front().identity || s.shard_count != shards.front().shard_count ||
        s.runs_total != shards.front().runs_total)
      throw std::invalid_argument(fmt::format(
          "{} and {} are shards of different sweeps (scenario, varied keys or shard count "
          "differ): merge only the shards of one sweep",
          dirs.front(), dirs[i]));
    if (const auto [slot, fresh] = seen.emplace(s.shard_index, dirs[i]); !fresh)
      throw std::invalid_argument(fmt::format("{} and {} both hold shard {}/{}", slot->second,
                                              dirs[i], s.shard_index, s.shard_count));
    merged.runs += s.runs;
    merged.failed += s.failed;
  }
  const int count = shards.front().shard_count;
  if (static_cast<long>(seen.size()) < count) {
    // Each missing shard by name when they are few; their number when the count is large.
    constexpr int kNamed = 20;
    std::string missing;
    if (count - static_cast<long>(seen.size()) <= kNamed) {
      for (int k = 1; k <= count; ++k)
        if (!seen.count(k))
          missing += fmt::format("{}{}/{}", missing.empty() ? "" : ", ", k, count);
    } else {
      missing = fmt::format("{} of {}", count - static_cast<long>(seen.size()), count);
    }
    throw std::invalid_argument(
        fmt::format("the merge is incomplete: shard(s) {} are missing", missing));
  }
  // Every run of the study in one shard or another: the shards' counts add up to the total.
  if (merged.runs != merged.runs_total)
    throw std::invalid_argument(fmt::format(
        "the shards' sweep.json count {} run(s) but the study's runs_total is {}: a sweep.json is "
        "damaged or edited",
        merged.runs, merged.runs_total));
  return merged;
}

}  // namespace hydroservo
