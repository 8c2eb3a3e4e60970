#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <thread>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "cli/coefficients.h"
#include "cli/commands.h"
#include "io/atomic_file.h"
#include "io/toml_reader.h"
#include "report/render.h"
#include "study/sweep.h"

namespace hydroservo::cli {
namespace {

struct SweepCliOptions {
  std::string scenario;
  std::vector<std::string> vary, spread, merge;
  std::string shard;
  std::string out = "hydroservo-sweep";
  SweepOptions sweep;
  bool json = false;
};

std::pair<std::string, std::string> KeyValue(const std::string& option, const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw std::invalid_argument(fmt::format("{} {}: write KEY=VALUES", option, text));
  return {text.substr(0, eq), text.substr(eq + 1)};
}

// V1,V2,... or LO:HI:N (N evenly spaced values, both ends included).
std::vector<double> Values(const std::string& key, const std::string& text) {
  if (text.find(':') == std::string::npos) return ParseNumbers("--vary " + key, text);
  std::string spaced = text;
  for (char& c : spaced)
    if (c == ':') c = ' ';
  const std::vector<double> v = ParseNumbers("--vary " + key, spaced);
  if (v.size() != 3 || v[2] < 2 || v[2] != std::floor(v[2]) || v[2] > 1e6)
    throw std::invalid_argument(
        fmt::format("--vary {}={}: LO:HI:N needs a whole N of at least 2", key, text));
  std::vector<double> out;
  for (int i = 0; i < static_cast<int>(v[2]); ++i)
    out.push_back(v[0] + (v[1] - v[0]) * i / (v[2] - 1));
  return out;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(fmt::format("{}: cannot open", path));
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

int Merge(const SweepCliOptions& o) {
  std::vector<std::string> tables;
  for (const std::string& dir : o.merge)
    tables.push_back(ReadFile((std::filesystem::path(dir) / "sweep.csv").string()));
  std::filesystem::create_directories(o.out);
  const std::string path = (std::filesystem::path(o.out) / "sweep.csv").string();
  WriteFileAtomically(path, MergeSweepTables(tables));
  fmt::print("hydroservo sweep --merge: {} shard table(s) into {}\n", tables.size(), path);
  return 0;
}

int Run(SweepCliOptions o) {
  if (!o.merge.empty()) return Merge(o);
  const std::string text = o.scenario.empty() ? std::string() : ReadFile(o.scenario);
  const std::string file = o.scenario.empty() ? "default scenario" : o.scenario;
  const toml::table base = ParseToml(text, file);
  std::vector<std::string> keys;
  for (const std::string& v : o.vary) {
    const auto [key, values] = KeyValue("--vary", v);
    o.sweep.grid.push_back({key, Values(key, values)});
    keys.push_back(key);
  }
  for (const std::string& s : o.spread) {
    const auto [key, value] = KeyValue("--spread", s);
    const std::vector<double> rel = ParseNumbers("--spread " + key, value);
    if (rel.size() != 1) throw std::invalid_argument(fmt::format("--spread {}: one number", s));
    o.sweep.spreads.push_back({key, rel[0]});
    keys.push_back(key);
  }
  if (!o.shard.empty()) {
    const auto slash = o.shard.find('/');
    if (slash == std::string::npos) throw std::invalid_argument("--shard takes K/N");
    o.sweep.shard_index = std::stoi(o.shard.substr(0, slash));
    o.sweep.shard_count = std::stoi(o.shard.substr(slash + 1));
  }
  o.sweep.keep_signals = o.sweep.shard_count == 1;
  const auto start = std::chrono::steady_clock::now();
  const std::vector<SweepRow> rows = RunSweep(base, file, o.sweep);
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::string csv = SweepHeader(keys);
  int failed = 0;
  for (const SweepRow& r : rows) {
    csv += SweepRowCsv(r);
    failed += r.metrics ? 0 : 1;
  }
  std::filesystem::create_directories(o.out);
  WriteFileAtomically((std::filesystem::path(o.out) / "sweep.csv").string(), csv);
  if (o.sweep.keep_signals) {
    Figure family{
        "sweep_responses",
        {{"responses of the sweep (first 20 runs)", "time (s)", "position (mm)", {}, false}}};
    for (std::size_t i = 0; i < rows.size() && i < 20; ++i) {
      if (!rows[i].metrics) continue;
      PlotSeries s{fmt::format("run {}", rows[i].index), {}, {}};
      for (std::size_t k = 0; k < keys.size(); ++k)
        s.label += fmt::format(" {}={:.4g}", keys[k], rows[i].values[k]);
      for (const SignalRow& row : rows[i].signals) {
        s.x.push_back(row.t_s);
        s.y.push_back(row.position_m * 1e3);
      }
      family.plots[0].series.push_back(s);
    }
    family.plots[0].legend = family.plots[0].series.size() <= 8;
    if (!family.plots[0].series.empty()) RenderFigures({family}, o.out);
  }
  if (o.json) {
    nlohmann::ordered_json j = nlohmann::ordered_json::array();
    for (const SweepRow& r : rows) {
      nlohmann::ordered_json row{{"run", r.index}};
      for (std::size_t k = 0; k < keys.size(); ++k) row[keys[k]] = r.values[k];
      row["ok"] = r.metrics.has_value();
      if (r.metrics) {
        row["rise_time_s"] =
            r.metrics->rise_time_s ? nlohmann::ordered_json(*r.metrics->rise_time_s) : nullptr;
        row["overshoot_percent"] = r.metrics->overshoot_percent
                                       ? nlohmann::ordered_json(*r.metrics->overshoot_percent)
                                       : nullptr;
        row["max_abs_load_pressure_pa"] = r.metrics->max_abs_load_pressure_pa;
        row["final_position_m"] = r.metrics->final_position_m;
      } else {
        row["error"] = r.error;
      }
      j.push_back(row);
    }
    std::puts(j.dump(2).c_str());
    return 0;
  }
  fmt::print("hydroservo sweep: {} run(s), {} failed, {:.3f} s wall on {} job(s) ({:.1f} runs/s)\n",
             rows.size(), failed, wall_s, o.sweep.jobs, static_cast<double>(rows.size()) / wall_s);
  fmt::print("  wrote {}\n", (std::filesystem::path(o.out) / "sweep.csv").string());
  return 0;
}

}  // namespace

void AddSweepCommand(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<SweepCliOptions>();
  o->sweep.jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  CLI::App* cmd =
      app.add_subcommand("sweep", "parameter study: a grid or Monte Carlo, in parallel");
  cmd->add_option("scenario", o->scenario, "scenario file (TOML); none: the built-in default");
  cmd->add_option("--vary", o->vary, "KEY=V1,V2,... or KEY=LO:HI:N, KEY as plant.mass_kg");
  cmd->add_option("--monte-carlo", o->sweep.monte_carlo, "number of random draws");
  cmd->add_option("--seed", o->sweep.seed, "seed of the draws")->capture_default_str();
  cmd->add_option("--spread", o->spread, "KEY=REL: relative standard deviation of KEY");
  cmd->add_option("--jobs", o->sweep.jobs, "threads (default: all cores)");
  cmd->add_option("--shard", o->shard, "K/N: run only the K-th of N disjoint slices");
  cmd->add_option("--merge", o->merge, "join the sweep.csv of these shard folders");
  cmd->add_option("--out", o->out, "output folder")->capture_default_str();
  cmd->add_flag("--json", o->json, "print the rows as JSON");
  cmd->callback([o, &exit_code] { exit_code = Run(*o); });
}

}  // namespace hydroservo::cli
