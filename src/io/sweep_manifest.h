#pragma once
// The record a sweep leaves beside its table, so that shards can be checked before they are
// merged: which study they belong to and which slice of it they ran.

#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace hydroservo {

struct SweepManifest {
  /// Everything that decides the runs: the scenario's text and the options that vary it.
  nlohmann::ordered_json identity;
  int shard_index = 1, shard_count = 1;
  long runs_total = 0;  ///< of the whole study
  long runs = 0;        ///< of this shard
  long failed = 0;
};

nlohmann::ordered_json ToJson(const SweepManifest& m);

/// @throws std::invalid_argument naming the file when it is missing or not a sweep manifest.
SweepManifest ReadSweepManifest(const std::string& path);
/// The sweep manifest in `text`, read from `path` (named in the messages).
/// @throws std::invalid_argument naming the file when it is not a sweep manifest.
SweepManifest ParseSweepManifest(std::string_view text, const std::string& path);

/// The manifest of the merged study.
/// @throws std::invalid_argument when the shards belong to different studies, a shard appears
/// twice or one is missing, naming the folders.
SweepManifest MergeSweepManifests(const std::vector<SweepManifest>& shards,
                                  const std::vector<std::string>& dirs);

}  // namespace hydroservo
