#include "study/sweep.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <iterator>
#include <map>
#include <random>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <fmt/format.h>

#include "io/scenario_override.h"
#include "simulation/simulator.h"

namespace hydroservo {
namespace {

void Put(std::string& out, const std::optional<double>& v) {
  out += ',';
  if (v && std::isfinite(*v)) fmt::format_to(std::back_inserter(out), "{}", *v);
}

}  // namespace

void SweepOptions::Validate() const {
  if (monte_carlo < 0) throw std::invalid_argument("--monte-carlo must be >= 0");
  if (monte_carlo > 0 && spreads.empty())
    throw std::invalid_argument("--monte-carlo needs at least one --spread KEY=REL");
  if (monte_carlo == 0 && grid.empty())
    throw std::invalid_argument("give --vary KEY=V1,V2,... or --monte-carlo N with --spread");
  if (monte_carlo > 0 && !grid.empty())
    throw std::invalid_argument("--vary and --monte-carlo do not go together");
  for (const Spread& s : spreads)
    if (!(s.relative >= 0.0) || !std::isfinite(s.relative))
      throw std::invalid_argument(fmt::format("--spread {}={:g}: must be >= 0", s.key, s.relative));
  if (jobs < 1) throw std::invalid_argument("--jobs must be >= 1");
  if (shard_count < 1 || shard_index < 1 || shard_index > shard_count)
    throw std::invalid_argument(
        fmt::format("--shard {}/{}: K/N needs 1 <= K <= N", shard_index, shard_count));
}

std::vector<SweepRun> PlanSweep(const toml::table& base, const std::string& file,
                                const SweepOptions& o) {
  o.Validate();
  std::vector<SweepRun> runs;
  if (o.monte_carlo > 0) {
    std::vector<double> nominal;
    for (const Spread& s : o.spreads) nominal.push_back(NominalValue(base, file, s.key));
    for (long i = 0; i < o.monte_carlo; ++i) {
      std::seed_seq seq{o.seed, static_cast<std::uint64_t>(i)};
      std::mt19937_64 rng(seq);
      std::normal_distribution<double> normal(0.0, 1.0);
      SweepRun run{i, {}};
      for (std::size_t k = 0; k < o.spreads.size(); ++k)
        run.values.emplace_back(o.spreads[k].key,
                                nominal[k] * (1.0 + o.spreads[k].relative * normal(rng)));
      runs.push_back(run);
    }
    return runs;
  }
  long total = 1;
  for (const Variation& v : o.grid) total *= static_cast<long>(v.values.size());
  for (long i = 0; i < total; ++i) {
    SweepRun run{i, {}};
    long rest = i;
    std::vector<std::pair<std::string, double>> values(o.grid.size());
    for (std::size_t k = o.grid.size(); k-- > 0;) {
      const long n = static_cast<long>(o.grid[k].values.size());
      values[k] = {o.grid[k].key, o.grid[k].values[static_cast<std::size_t>(rest % n)]};
      rest /= n;
    }
    run.values = values;
    runs.push_back(run);
  }
  return runs;
}

std::vector<SweepRow> RunSweep(const toml::table& base, const std::string& file,
                               const SweepOptions& o) {
  std::vector<SweepRun> runs;
  for (const SweepRun& r : PlanSweep(base, file, o))
    if (r.index % o.shard_count == o.shard_index - 1) runs.push_back(r);
  std::vector<SweepRow> rows(runs.size());
  std::atomic<std::size_t> next{0};
  const auto worker = [&]() {
    for (std::size_t i = next++; i < runs.size(); i = next++) {
      SweepRow& row = rows[i];
      row.index = runs[i].index;
      for (const auto& kv : runs[i].values) row.values.push_back(kv.second);
      try {
        std::string where = fmt::format("{} (run {}:", file, row.index);
        for (const auto& [key, value] : runs[i].values)
          where += fmt::format(" {} = {:g}", key, value);
        const Scenario s = OverrideScenario(base, where + ")", runs[i].values);
        SimulationResult r = Simulate(s);
        row.metrics = ComputeMetrics(r.signals, s.reference, s.closed_loop());
        row.steps = r.counters.steps;
        row.rhs_evaluations = r.counters.rhs_evaluations;
        if (o.keep_signals) row.signals = std::move(r.signals);
      } catch (const std::exception& e) {
        row.error = e.what();
      }
    }
  };
  std::vector<std::thread> threads;
  for (int j = 1; j < o.jobs; ++j) threads.emplace_back(worker);
  worker();
  for (std::thread& t : threads) t.join();
  return rows;
}

std::string SweepHeader(const std::vector<std::string>& keys) {
  std::string h = "run";
  for (const auto& k : keys) h += "," + k;
  h += ",rise_time_s,settling_time_s,overshoot_percent,steady_state_error_m,peak_speed_m_s,"
       "max_abs_load_pressure_pa,final_position_m,rms_tracking_error_m,max_tracking_error_m,"
       "steps,rhs_evaluations,error\n";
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
  fmt::format_to(std::back_inserter(out), ",{},{},", row.steps, row.rhs_evaluations);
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

std::string MergeSweepTables(const std::vector<std::string>& tables) {
  std::string header;
  std::map<long, std::string> rows;
  for (const std::string& t : tables) {
    std::istringstream in(t);
    std::string line;
    if (!std::getline(in, line)) throw std::invalid_argument("an empty sweep table");
    if (header.empty()) header = line;
    if (line != header) throw std::invalid_argument("the sweep tables have different columns");
    while (std::getline(in, line)) {
      if (line.empty()) continue;
      const long index = std::stol(line.substr(0, line.find(',')));
      if (!rows.emplace(index, line).second)
        throw std::invalid_argument(fmt::format("run {} appears in two shards", index));
    }
  }
  std::string out = header + "\n";
  for (const auto& [index, line] : rows) out += line + "\n";
  return out;
}

}  // namespace hydroservo
