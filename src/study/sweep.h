#pragma once
// Parameter studies: a grid over scenario keys or Monte Carlo draws, run in parallel, each run
// deterministic and independent of how many run at once or on which machine. Rows stream out in
// run order as they finish, so memory stays flat in the number of runs.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "simulation/force_metrics.h"
#include "simulation/metrics.h"
#include "simulation/signal_log.h"
#include "simulation/simulation_error.h"
#include "study/spread.h"

namespace hydroservo {

struct Variation {
  std::string key;  ///< dotted scenario key, "plant.mass_kg"
  std::vector<double> values;
};

/// A study beyond this many runs is refused before it starts: at a few milliseconds a run, a
/// billion take weeks on a machine's cores, and a larger grid (16 keys of 16 values is 2^64) does
/// not fit the run index at all.
inline constexpr long kMaxSweepRuns = 1'000'000'000;
/// --corners runs 2^k corners: 20 keys are a million runs.
inline constexpr std::size_t kMostCornerKeys = 20;
/// More threads than this cost memory and gain nothing on any machine the tool runs on.
inline constexpr int kMaxSweepJobs = 4096;

struct SweepOptions {
  std::vector<Variation> grid;  ///< every combination, the first key varying slowest
  int monte_carlo = 0;          ///< > 0: this many draws instead of a grid
  std::uint64_t seed = 1;
  std::vector<Spread> spreads;  ///< Monte Carlo: each key drawn by its shape (study/spread.h)
  /// With spreads and no monte_carlo: the 2^k corners, each key at nominal (1 +- relative), the
  /// first key's sign varying slowest (run 0: every key low).
  bool corners = false;
  /// false (the default): what the reader designs for the plant (a PID's feedforward, the state
  /// feedback's gains, the pressure transducers' full scale) is designed once, on the nominal
  /// scenario, and every run perturbs the plant under that controller, as a robustness study
  /// must; true: each run's reader designs for its own perturbed plant. Feedback linearization's
  /// inverse model and the press cycle's piston areas are the run's plant's either way (the laws
  /// read the plant as they run).
  bool redesign = false;
  int jobs = 1;
  int shard_index = 1, shard_count = 1;  ///< run only the runs i with i % count == index - 1
  long keep_signals_of_first = 0;        ///< rows of runs below this index carry their signals
  /// This shard's first runs, already in the table (sweep --resume): RunSweep starts after them.
  long resume_after = 0;
  /// @throws std::invalid_argument naming the option and the rule.
  void Validate() const;
};

struct SweepRun {
  long index;
  std::vector<std::pair<std::string, double>> values;
};

/// The runs of a study (all shards), each made on demand from its index: a grid point, or a Monte
/// Carlo draw from a generator seeded with (seed, index), so that a run's values depend on
/// neither jobs nor shards and a plan of a million runs costs no memory.
class SweepPlan {
 public:
  /// Checks the options and every key before the first run: each grid value applied on its own,
  /// each spread key at its nominal value, as the scenario file would check it.
  /// @throws std::invalid_argument for bad options, ScenarioError naming the key and the rule.
  SweepPlan(const toml::table& base, const std::string& file, const SweepOptions& o);
  long size() const { return size_; }
  SweepRun Run(long index) const;
  /// The varied keys, in the order of the table's columns.
  const std::vector<std::string>& keys() const { return keys_; }

 private:
  SweepOptions o_;
  std::vector<double> nominal_;
  std::vector<std::string> keys_;
  long size_ = 0;
};

struct SweepRow {
  long index;
  std::vector<double> values;
  std::optional<RunMetrics> metrics;    ///< empty when the run failed
  long steps = 0, rhs_evaluations = 0;  ///< up to the stop for a run that stopped
  /// The pump's (or constant supply's) hydraulic work over a completed run, J (EnergyBalance).
  std::optional<double> pump_work_j;
  /// The method that ran (auto's choice): dopri5, dopri5+spool (the spool in closed form),
  /// rosenbrock, bdf or rk4; empty for a run refused before it started.
  std::string solver;
  /// A press cycle's verdict (held, not_reached, not_held: simulation/force_metrics.h); empty
  /// for another controller or a failed run.
  std::string press_verdict;
  /// The chambers' peaks and a press cycle's verdict (metrics.json's chambers and press); empty
  /// for a plant without chambers (the paper's) or a failed run.
  std::optional<ForceMetrics> force;
  bool step = false;  ///< the run tracks a step reference: RunVerdict judges it
  /// Why the run ended (completed, or its stop's kind); none for a run refused before it started.
  std::optional<TerminationStatus> status;
  std::string error;  ///< the stop's or the refusal's message; empty for a completed run
  /// What `simulate` warns of for this run: RunWarnings (a unit slip, a gain the firmware drops or
  /// moves by over 1 %, an open-loop command the valve clips) and ResultWarnings (a press cycle
  /// that did not hold its force or pressed past it, end-stop contacts).
  std::vector<std::string> warnings;
  SignalLog signals;  ///< empty unless index < keep_signals_of_first
};

/// What a run's step response came to: "settled" (a settling time), "oscillating" (a sustained
/// oscillation wider than the settling band), "unsettled" (still moving at the end), "failed"
/// (no metrics: the error column says why), or "" where there is no step to judge (another
/// reference, an open loop, an output grid too coarse for the metrics).
std::string RunVerdict(const SweepRow& row);

/// sweep.csv's stop column: the status's name (step_collapse, too_much_work, ...) for a run that
/// stopped before its end, "" for one that completed or was refused before it started.
std::string StopName(const SweepRow& row);

struct SweepSummary {
  long runs = 0;    ///< of this shard
  long failed = 0;  ///< runs whose row carries an error
};

/// Runs this shard's runs of `plan` (made from the same base, file and options) on o.jobs threads
/// and hands each row to `sink` on the calling thread, in index order, as soon as it and every
/// row before it are done. At most a few rows per job wait at once, whatever the number of runs.
/// @throws what `sink` throws, after the running runs end.
SweepSummary RunSweep(const toml::table& base, const std::string& file, const SweepPlan& plan,
                      const SweepOptions& o, const std::function<void(SweepRow&)>& sink);

/// The base with the nominal scenario's controller and pressure transducers written out, every
/// designed value spelled as a key, so that runs that change the plant keep them (the TOML writer
/// spells what the reader designed; io/scenario_toml.h).
/// @throws ScenarioError as the reader does for the base.
toml::table FreezeDesign(const toml::table& base, const std::string& file);

/// The table as CSV: run, the varied keys, the metrics, the counters, the chambers' peaks, a press
/// cycle's force error and peak, the press verdict and the error.
std::string SweepHeader(const std::vector<std::string>& keys);
std::string SweepRowCsv(const SweepRow& row);

/// Joins the CSV tables of shards into the one a single machine writes, byte for byte.
/// @param names the tables' files, for the messages (default: "shard table K").
/// @throws std::invalid_argument naming the table and line when the headers differ, a table's
/// last row is cut, a row breaks CheckSweepRow (study/sweep_row_check.h), a run appears twice, or
/// the runs are not exactly 0 .. total_runs - 1.
std::string MergeSweepTables(const std::vector<std::string>& tables, long total_runs,
                             const std::vector<std::string>& names = {});

}  // namespace hydroservo
