#include "study/sweep.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <condition_variable>
#include <iterator>
#include <map>
#include <mutex>
#include <random>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <thread>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "io/scenario_override.h"
#include "io/scenario_toml.h"
#include "io/toml_reader.h"
#include "model/plant_kinds.h"
#include "simulation/force_metrics.h"
#include "simulation/result_warnings.h"
#include "simulation/simulator.h"
#include "study/sweep_row_check.h"

namespace hydroservo {
namespace {

void Put(std::string& out, const std::optional<double>& v) {
  out += ',';
  if (v && std::isfinite(*v)) fmt::format_to(std::back_inserter(out), "{}", *v);
}

// The scenario with one key changed, checked; an error names the option that changed it (the
// table it made may not be in the file at all).
void CheckOneValue(const toml::table& base, const std::string& file, const char* option,
                   const std::string& key, double value) {
  const std::string by = fmt::format("{} {}={:g}: ", option, key, value);
  try {
    OverrideScenario(base, file, {{key, value}});
  } catch (const WholeNumberError& e) {
    throw WholeNumberError(by + e.what());
  } catch (const ScenarioError& e) {
    throw ScenarioError(by + e.what());
  }
}

}  // namespace

void SweepOptions::Validate() const {
  if (monte_carlo < 0) throw std::invalid_argument("--monte-carlo must be >= 0");
  if (monte_carlo > 0 && spreads.empty())
    throw std::invalid_argument("--monte-carlo needs at least one --spread KEY=REL");
  if (corners && (monte_carlo > 0 || spreads.empty() || !grid.empty()))
    throw std::invalid_argument(
        "--corners runs each --spread key at nominal (1 +- REL): give --spread, and neither "
        "--monte-carlo nor --vary");
  if (corners)
    for (const Spread& s : spreads) {
      if (s.shape != SpreadShape::kNormal)
        throw std::invalid_argument(fmt::format(
            "--spread {}={:g}:{} with --corners: a corner is nominal (1 +- REL), with no shape; "
            "give --spread {}={:g}",
            s.key, s.relative, ToString(s.shape), s.key, s.relative));
      if (!(s.relative < 1.0))
        throw std::invalid_argument(fmt::format(
            "--spread {}={:g} with --corners: the low corner, nominal (1 - REL), is 0 or of the "
            "other sign: REL must be below 1",
            s.key, s.relative));
    }
  if (corners && spreads.size() > kMostCornerKeys)
    throw std::invalid_argument(fmt::format(
        "--corners with {} keys is 2^{} runs; at most {} keys (2^{} runs): sample more keys with "
        "--monte-carlo",
        spreads.size(), spreads.size(), kMostCornerKeys, kMostCornerKeys));
  if (monte_carlo == 0 && !corners && !spreads.empty())
    throw std::invalid_argument(
        "--spread needs --monte-carlo N with N >= 1 draws, or --corners: a grid (--vary) draws "
        "nothing");
  if (monte_carlo == 0 && !corners && grid.empty())
    throw std::invalid_argument(
        "give --vary KEY=V1,V2,..., --monte-carlo N with --spread, or --corners with --spread");
  if (monte_carlo > 0 && !grid.empty())
    throw std::invalid_argument("--vary and --monte-carlo do not go together");
  // A value given twice runs the same scenario twice and weighs it double in the table's
  // statistics: a typo (5:5:3, or 10,12,10), refused.
  for (const Variation& v : grid) {
    std::vector<double> sorted = v.values;
    std::sort(sorted.begin(), sorted.end());
    if (const auto twice = std::adjacent_find(sorted.begin(), sorted.end()); twice != sorted.end())
      throw std::invalid_argument(
          fmt::format("--vary {}: the value {:g} is given more than once: give each value once "
                      "(LO:HI:N with HI != LO; one value as --vary {}=V)",
                      v.key, *twice, v.key));
  }
  for (const Spread& s : spreads) {
    if (!(s.relative >= 0.0) || !std::isfinite(s.relative))
      throw std::invalid_argument(fmt::format("--spread {}={:g}: must be >= 0", s.key, s.relative));
    // A standard deviation of more than the value itself draws a sign flip in one run of six:
    // most likely a percentage typed as a fraction (20 for 20 %).
    if (s.relative > 1.0)
      throw std::invalid_argument(fmt::format(
          "--spread {}={:g}: a relative standard deviation of {:g} % of the nominal value; give "
          "a fraction of at most 1 ({:g} for {:g} %)",
          s.key, s.relative, 100.0 * s.relative, s.relative / 100.0, s.relative));
  }
  if (jobs < 1 || jobs > kMaxSweepJobs)
    throw std::invalid_argument(
        fmt::format("--jobs must be in [1, {}] (threads), not {}", kMaxSweepJobs, jobs));
  if (monte_carlo > kMaxSweepRuns)
    throw std::invalid_argument(
        fmt::format("--monte-carlo {} draws: a study runs at most {}", monte_carlo, kMaxSweepRuns));
  // In floating point: the product of the values' counts may not fit any integer.
  double runs = 1.0;
  for (const Variation& v : grid) runs *= static_cast<double>(v.values.size());
  if (runs > static_cast<double>(kMaxSweepRuns)) {
    std::vector<std::size_t> counts;
    for (const Variation& v : grid) counts.push_back(v.values.size());
    throw std::invalid_argument(
        fmt::format("--vary: the grid holds {} = {:.3g} runs; a study runs at most {}: vary "
                    "fewer keys or values, or sample the space with --monte-carlo",
                    fmt::join(counts, " x "), runs, kMaxSweepRuns));
  }
  std::vector<std::string> keys;
  for (const Variation& v : grid) keys.push_back(v.key);
  for (const Spread& s : spreads) keys.push_back(s.key);
  std::sort(keys.begin(), keys.end());
  if (const auto twice = std::adjacent_find(keys.begin(), keys.end()); twice != keys.end())
    throw std::invalid_argument(
        fmt::format("{} is varied twice: give each key once, with all its values", *twice));
  if (shard_count < 1 || shard_index < 1 || shard_index > shard_count)
    throw std::invalid_argument(
        fmt::format("--shard {}/{}: K/N needs 1 <= K <= N", shard_index, shard_count));
}

SweepPlan::SweepPlan(const toml::table& base, const std::string& file, const SweepOptions& o)
    : o_(o) {
  o_.Validate();
  OverrideScenario(base, file, {});  // the scenario itself, before any key is varied
  if (o_.monte_carlo > 0 || o_.corners) {
    for (const Spread& s : o_.spreads) {
      try {
        nominal_.push_back(NominalValue(base, file, s.key));
      } catch (const ScenarioError& e) {
        throw ScenarioError(fmt::format("--spread {}={:g}: {}", s.key, s.relative, e.what()));
      }
      // A relative spread around 0 draws 0 every time: a study that varies nothing, refused.
      if (nominal_.back() == 0.0 && s.relative > 0.0)
        throw std::invalid_argument(fmt::format(
            "--spread {}={:g}: {} is 0 in {}, and a relative spread around 0 draws only 0: set a "
            "nonzero value in the scenario file, or sweep it with --vary",
            s.key, s.relative, s.key, file));
      CheckOneValue(base, file, "--spread", s.key, nominal_.back());
      // A whole-number key (bits, samples, a seed) would refuse every draw: refused before the
      // first. A trial value's other rules are the draws' own business.
      try {
        OverrideScenario(base, file, {{s.key, nominal_.back() + 0.5}});
      } catch (const WholeNumberError&) {
        throw std::invalid_argument(fmt::format(
            "--spread {}={:g}: {} takes whole numbers and a spread draws real ones: sweep it "
            "with --vary {}=V1,V2,...",
            s.key, s.relative, s.key, s.key));
      } catch (const ScenarioError&) {
      }
      keys_.push_back(s.key);
    }
    size_ = o_.corners ? 1L << o_.spreads.size() : o_.monte_carlo;
    return;
  }
  // Each value on its own: this costs one scenario check per value, not per combination, and
  // finds a misspelt key or a value outside its rule before the first run.
  size_ = 1;
  for (const Variation& v : o_.grid) {
    for (double value : v.values) CheckOneValue(base, file, "--vary", v.key, value);
    keys_.push_back(v.key);
    size_ *= static_cast<long>(v.values.size());
  }
}

SweepRun SweepPlan::Run(long index) const {
  SweepRun run{index, {}};
  if (o_.monte_carlo > 0) {
    std::seed_seq seq{o_.seed, static_cast<std::uint64_t>(index)};
    std::mt19937_64 rng(seq);
    std::normal_distribution<double> normal(0.0, 1.0);
    for (std::size_t k = 0; k < o_.spreads.size(); ++k)
      run.values.emplace_back(o_.spreads[k].key, Draw(o_.spreads[k], nominal_[k], rng, normal));
    return run;
  }
  if (o_.corners) {
    const std::size_t n = o_.spreads.size();
    for (std::size_t k = 0; k < n; ++k) {
      const bool high = (index >> (n - 1 - k)) & 1;
      run.values.emplace_back(o_.spreads[k].key,
                              nominal_[k] * (1.0 + (high ? 1.0 : -1.0) * o_.spreads[k].relative));
    }
    return run;
  }
  long rest = index;
  run.values.resize(o_.grid.size());
  for (std::size_t k = o_.grid.size(); k-- > 0;) {
    const long n = static_cast<long>(o_.grid[k].values.size());
    run.values[k] = {o_.grid[k].key, o_.grid[k].values[static_cast<std::size_t>(rest % n)]};
    rest /= n;
  }
  return run;
}

namespace {

SweepRow RunOne(const toml::table& base, const std::string& file, const SweepRun& run,
                bool keep_signals, AvrTargets& targets) {
  SweepRow row;
  row.index = run.index;
  for (const auto& kv : run.values) row.values.push_back(kv.second);
  try {
    std::string where = fmt::format("{} (run {}:", file, row.index);
    for (const auto& [key, value] : run.values) where += fmt::format(" {} = {:g}", key, value);
    const Scenario s = OverrideScenario(base, where + ")", run.values);
    SimulationResult r = Simulate(s, {.return_stopped_run = true, .avr_targets = &targets});
    row.status = r.status;
    row.steps = r.counters.steps;
    row.rhs_evaluations = r.counters.rhs_evaluations;
    // A failed run names its method too: where it helps most.
    row.solver = SolverName(r.counters.method, r.counters.spool_in_closed_form);
    if (!r.completed()) {
      row.error = r.message;
      if (keep_signals) row.signals = std::move(r.signals);  // the log up to the stop
      return row;
    }
    row.metrics = ComputeMetrics(r.signals, s.reference, s.tracks_reference());
    row.pump_work_j = r.energy.pump_work_j;
    row.step = s.reference.is_step() && s.tracks_reference();
    row.warnings = RunWarnings(s);
    row.force = ComputeForceMetrics(r.signals, PressDwell(s));
    if (row.force && row.force->press) row.press_verdict = ToString(row.force->press->outcome);
    for (std::string& w : ResultWarnings(s, r)) row.warnings.push_back(std::move(w));
    if (keep_signals) row.signals = std::move(r.signals);
  } catch (const std::exception& e) {
    row.error = e.what();
  }
  return row;
}

}  // namespace

toml::table FreezeDesign(const toml::table& base, const std::string& file) {
  const Scenario nominal = OverrideScenario(base, file, {});
  // Its own name, so that a message at one of its keys does not point at a line of the user's.
  toml::table written =
      ParseToml(ScenarioToToml(nominal), file + " (its nominal design, as hydroservo writes it)");
  // The transducers' full scale defaults to the plant's supply: spelled, it stays the nominal's.
  if (toml::table* sensors = written["pressure_sensors"].as_table();
      sensors && !sensors->contains("max_pressure_pa"))
    sensors->insert("max_pressure_pa", RangesOf(nominal.plant).supply_pressure_pa);
  toml::table frozen = base;
  for (const char* name : {"controller", "pressure_sensors"})
    if (const toml::table* t = written[name].as_table()) frozen.insert_or_assign(name, *t);
  return frozen;
}

SweepSummary RunSweep(const toml::table& given, const std::string& file, const SweepPlan& plan,
                      const SweepOptions& o, const std::function<void(SweepRow&)>& sink) {
  const toml::table base = o.redesign ? given : FreezeDesign(given, file);
  // This shard's runs are first + k stride, k = 0 .. count - 1.
  const long first = o.shard_index - 1, stride = o.shard_count;
  const long count = plan.size() > first ? (plan.size() - first + stride - 1) / stride : 0;
  // Workers run at most `window` rows ahead of the sink, which takes them in order.
  const long window = 4L * o.jobs;
  std::mutex mutex;
  std::condition_variable changed;
  std::map<long, SweepRow> done;
  long next = o.resume_after, flushed = o.resume_after;
  bool stop = false;
  const auto worker = [&]() {
    AvrTargets targets;  // a PIL scenario's ELF loaded once per worker, rebooted per run
    for (;;) {
      long k;
      {
        std::unique_lock lock(mutex);
        changed.wait(lock, [&] { return stop || next >= count || next < flushed + window; });
        if (stop || next >= count) return;
        k = next++;
      }
      const long index = first + k * stride;
      SweepRow row = RunOne(base, file, plan.Run(index), index < o.keep_signals_of_first, targets);
      {
        std::lock_guard lock(mutex);
        done.emplace(k, std::move(row));
      }
      changed.notify_all();
    }
  };
  std::vector<std::thread> threads;
  // No more threads than runs. The rows do not depend on how many run, so a system that refuses
  // another thread (its limit on processes, memory) leaves the sweep to the ones it started.
  const long thread_count = std::min<long>(o.jobs, std::max(count, 1L));
  for (long j = 0; j < thread_count; ++j) {
    try {
      threads.emplace_back(worker);
    } catch (const std::system_error& e) {
      if (threads.empty())
        throw std::runtime_error(fmt::format("cannot start a sweep thread: {}", e.what()));
      break;
    }
  }
  const auto finish = [&]() {
    {
      std::lock_guard lock(mutex);
      stop = true;
    }
    changed.notify_all();
    for (std::thread& t : threads) t.join();
  };
  SweepSummary summary;
  try {
    while (flushed < count) {
      SweepRow row;
      {
        std::unique_lock lock(mutex);
        changed.wait(lock, [&] { return done.count(flushed) > 0; });
        row = std::move(done.extract(flushed).mapped());
      }
      ++summary.runs;
      if (!row.metrics) ++summary.failed;
      sink(row);
      {
        std::lock_guard lock(mutex);
        ++flushed;
      }
      changed.notify_all();
    }
  } catch (...) {
    finish();
    throw;
  }
  finish();
  return summary;
}

std::string StopName(const SweepRow& row) {
  if (!row.status || *row.status == TerminationStatus::kCompleted) return "";
  return std::string(TerminationStatusName(*row.status));
}

std::string RunVerdict(const SweepRow& row) {
  return row.metrics ? StepVerdict(*row.metrics, row.step) : "failed";
}

std::string SweepHeader(const std::vector<std::string>& keys) {
  std::string h = "run";
  for (const auto& k : keys) h += "," + k;
  h += ",rise_time_s,settling_time_s,overshoot_percent,steady_state_error_m,peak_speed_m_s,"
       "max_abs_load_pressure_pa,final_position_m,rms_tracking_error_m,max_tracking_error_m,"
       "steps,rhs_evaluations,solver,verdict,oscillation_amplitude_m,oscillation_frequency_hz,"
       "pump_work_j,";
  h += "max_cap_pressure_pa,max_rod_pressure_pa,max_abs_piston_force_n,press_worst_error_n,"
       "press_peak_force_n,";
  h += "press_verdict,stop,error\n";
  return h;
}

std::string SweepRowCsv(const SweepRow& row) {
  std::string out = fmt::format("{}", row.index);
  for (double v : row.values) fmt::format_to(std::back_inserter(out), ",{}", v);
  const RunMetrics m = row.metrics.value_or(RunMetrics{});
  const bool ok = row.metrics.has_value();
  Put(out, m.rise_time_s);
  Put(out, m.settling_time_s);
  Put(out, m.overshoot_percent);
  Put(out, m.steady_state_error_m);
  Put(out, ok ? std::optional<double>(m.peak_speed_m_s) : std::nullopt);
  Put(out, ok ? std::optional<double>(m.max_abs_load_pressure_pa) : std::nullopt);
  Put(out, ok ? std::optional<double>(m.final_position_m) : std::nullopt);
  Put(out, m.rms_tracking_error_m);
  Put(out, m.max_tracking_error_m);
  fmt::format_to(std::back_inserter(out), ",{},{},{},{}", row.steps, row.rhs_evaluations,
                 row.solver, RunVerdict(row));
  const std::optional<SustainedOscillation>& swing = m.oscillation;
  Put(out, swing ? std::optional<double>(swing->amplitude_m) : std::nullopt);
  Put(out, swing ? std::optional<double>(swing->frequency_hz) : std::nullopt);
  Put(out, row.pump_work_j);
  // A plant with chambers: their peaks; a press cycle: its worst force error and peak force.
  const std::optional<ForceMetrics>& f = row.force;
  const std::optional<PressVerdict> press = f ? f->press : std::nullopt;
  Put(out, f ? std::optional<double>(f->max_cap_pressure_pa) : std::nullopt);
  Put(out, f ? std::optional<double>(f->max_rod_pressure_pa) : std::nullopt);
  Put(out, f ? std::optional<double>(f->max_abs_piston_force_n) : std::nullopt);
  Put(out, press ? std::optional<double>(press->worst_error_n) : std::nullopt);
  Put(out, press ? std::optional<double>(press->peak_force_n) : std::nullopt);
  fmt::format_to(std::back_inserter(out), ",{},{},", row.press_verdict, StopName(row));
  // The error in quotes, with quotes doubled (RFC 4180), on one line.
  std::string error = row.error;
  std::replace(error.begin(), error.end(), '\n', ' ');
  if (!error.empty()) {
    std::string quoted = "\"";
    for (char c : error) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
    out += quoted + "\"";
  }
  return out + "\n";
}

std::string MergeSweepTables(const std::vector<std::string>& tables, long total_runs,
                             const std::vector<std::string>& names) {
  std::string header;
  std::vector<std::string> columns;
  std::map<long, std::string> rows;
  for (std::size_t t = 0; t < tables.size(); ++t) {
    const std::string name = t < names.size() ? names[t] : fmt::format("shard table {}", t + 1);
    std::istringstream in(tables[t]);
    std::string line;
    if (!std::getline(in, line)) throw std::invalid_argument(name + ": an empty sweep table");
    if (header.empty()) {
      header = line;
      columns = SweepFields(header);
    }
    if (line != header)
      throw std::invalid_argument(name + ": the sweep tables have different columns");
    if (tables[t].back() != '\n')
      throw std::invalid_argument(fmt::format(
          "{}: the last row is cut (no end of line): the shard is damaged or unfinished; run it "
          "again",
          name));
    for (long number = 2; std::getline(in, line); ++number) {
      long index = -1;
      try {
        index = CheckSweepRow(columns, line);
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(fmt::format(
            "{} line {}: {}: the row is cut, glued to another or edited; run the shard again", name,
            number, e.what()));
      }
      if (!rows.emplace(index, line).second)
        throw std::invalid_argument(fmt::format("run {} appears in two shards", index));
    }
  }
  // Unique indices, all below the total, as many as the total: exactly 0 .. total - 1.
  if (static_cast<long>(rows.size()) != total_runs ||
      (!rows.empty() && (rows.begin()->first < 0 || rows.rbegin()->first >= total_runs)))
    throw std::invalid_argument(
        fmt::format("the shards hold {} run(s) of the study's {}: a shard is missing rows",
                    rows.size(), total_runs));
  std::string out = header + "\n";
  for (const auto& [index, line] : rows) out += line + "\n";
  return out;
}

}  // namespace hydroservo
