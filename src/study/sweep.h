#pragma once
// Parameter studies: a grid over scenario keys or Monte Carlo draws, run in parallel, each run
// deterministic and independent of how many run at once or on which machine.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "simulation/metrics.h"
#include "simulation/signal_log.h"

namespace hydroservo {

struct Variation {
  std::string key;  ///< dotted scenario key, "plant.mass_kg"
  std::vector<double> values;
};

struct Spread {
  std::string key;
  double relative;  ///< standard deviation relative to the nominal value
};

struct SweepOptions {
  std::vector<Variation> grid;  ///< every combination, the first key varying slowest
  int monte_carlo = 0;          ///< > 0: this many draws instead of a grid
  std::uint64_t seed = 1;
  std::vector<Spread> spreads;  ///< Monte Carlo: value = nominal (1 + relative N(0, 1))
  int jobs = 1;
  int shard_index = 1, shard_count = 1;  ///< run only the runs i with i % count == index - 1
  bool keep_signals = false;             ///< keep each run's signals (for plots)
  /// @throws std::invalid_argument naming the option and the rule.
  void Validate() const;
};

struct SweepRun {
  long index;
  std::vector<std::pair<std::string, double>> values;
};

struct SweepRow {
  long index;
  std::vector<double> values;
  std::optional<RunMetrics> metrics;  ///< empty when the run failed
  long steps = 0, rhs_evaluations = 0;
  std::string error;
  SignalLog signals;
};

/// Every run of the study (all shards), in index order. Monte Carlo draws come from a generator
/// seeded with (seed, index), so a run's values do not depend on jobs or shards.
std::vector<SweepRun> PlanSweep(const toml::table& base, const std::string& file,
                                const SweepOptions& o);

/// Runs this shard's runs on o.jobs threads; rows in index order. A failing run keeps its error.
std::vector<SweepRow> RunSweep(const toml::table& base, const std::string& file,
                               const SweepOptions& o);

/// The table as CSV: run, the varied keys, the metrics, the counters and the error.
std::string SweepHeader(const std::vector<std::string>& keys);
std::string SweepRowCsv(const SweepRow& row);

/// Joins the CSV tables of shards into the one a single machine writes, byte for byte.
/// @throws std::invalid_argument when the headers differ or a run appears twice.
std::string MergeSweepTables(const std::vector<std::string>& tables);

}  // namespace hydroservo
