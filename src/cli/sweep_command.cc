#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <tuple>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "cli/coefficients.h"
#include "cli/commands.h"
#include "cli/progress.h"
#include "cli/sweep_press_figure.h"
#include "io/atomic_file.h"
#include "io/number_text.h"
#include "io/output_folder.h"
#include "io/run_manifest.h"
#include "io/scenario_file.h"
#include "io/scenario_override.h"
#include "io/sha256.h"
#include "io/sweep_manifest.h"
#include "io/toml_reader.h"
#include "io/whole_file.h"
#include "model/signal_names.h"
#include "report/render.h"
#include "study/sweep.h"
#include "study/sweep_resume.h"

namespace hydroservo::cli {
namespace {

struct SweepCliOptions {
  std::string scenario;
  std::vector<std::string> vary, spread, merge;
  std::string shard;
  std::string out = "hydroservo-sweep";
  std::string plot = "summary";
  SweepOptions sweep;
  bool json = false;
  bool quiet = false;
  int progress_every_s = 0;  // --progress: a line every so many seconds, 0 none
  bool resume = false;
};

// The table being written and the study it belongs to, beside sweep.csv: fixed names, which the
// folder's lock makes safe, so that --resume finds them after an interrupt.
constexpr const char* kTablePartial = "sweep.csv.partial";
constexpr const char* kStudyPartial = "sweep.json.partial";

constexpr std::chrono::milliseconds kFlushEvery{250};

// The responses figure draws the first runs only: a family of more lines is unreadable.
constexpr long kPlottedResponses = 20;

std::pair<std::string, std::string> KeyValue(const std::string& option, const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw std::invalid_argument(fmt::format("{} {}: write KEY=VALUES", option, text));
  return {text.substr(0, eq), text.substr(eq + 1)};
}

// A study with failed runs is not a success, though its table is whole.
int ReportFailures(long failed, long runs, const std::filesystem::path& table) {
  if (failed == 0) return 0;
  std::fprintf(stderr,
               "hydroservo: error: %ld of %ld run(s) failed; the reasons are in the error column "
               "of %s\n",
               failed, runs, table.string().c_str());
  return 1;
}

int Merge(const SweepCliOptions& o) {
  std::vector<std::string> tables, names, jsons;
  std::vector<SweepManifest> manifests;
  for (const std::string& dir : o.merge) {
    const std::string json = (std::filesystem::path(dir) / "sweep.json").string();
    try {
      jsons.push_back(ReadWholeFile(json));
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(fmt::format(
          "{}: each folder to merge needs the sweep.json that sweep --shard writes", e.what()));
    }
    manifests.push_back(ParseSweepManifest(jsons.back(), json));
    names.push_back((std::filesystem::path(dir) / "sweep.csv").string());
    tables.push_back(ReadWholeFile(names.back()));
    // Each shard's counts bounded by the rows its table holds, before they are added up.
    const long rows =
        static_cast<long>(std::count(tables.back().begin(), tables.back().end(), '\n')) - 1;
    if (rows != manifests.back().runs)
      throw std::invalid_argument(fmt::format(
          "{}/sweep.csv holds {} run(s) but its sweep.json says {}: the shard is damaged or "
          "unfinished; run it again",
          dir, rows, manifests.back().runs));
  }
  const SweepManifest merged = MergeSweepManifests(manifests, o.merge);
  const std::string table = MergeSweepTables(tables, merged.runs_total, names);
  // The bytes merged are what each shard's run wrote, by its manifest: checked last, so that the
  // checks above say what is wrong with a table, not only that it changed.
  for (std::size_t i = 0; i < o.merge.size(); ++i) {
    CheckRunBytes(names[i], tables[i]);
    CheckRunBytes(std::filesystem::path(o.merge[i]) / "sweep.json", jsons[i]);
  }
  // The merged table into a shard's folder would replace that shard's, which a second merge needs.
  std::error_code ec;
  for (const std::string& dir : o.merge)
    if (std::filesystem::equivalent(dir, o.out, ec))
      throw std::invalid_argument(fmt::format(
          "--out {} is the shard folder {}: the merged table would replace that shard's; give "
          "--out a folder of its own",
          o.out, dir));
  const OutputFolder folder(o.out, "sweep --merge");
  const std::filesystem::path path = std::filesystem::path(o.out) / "sweep.csv";
  RunFiles files(folder.dir());
  files.Add("sweep.csv").Write(table);
  files.Add("sweep.json").Write(ToJson(merged).dump(2) + "\n");
  files.Commit({{"command", "sweep --merge"}, {"sweep", merged.identity}});
  fmt::print("hydroservo sweep --merge: {} shard table(s), {} run(s) into {}\n", tables.size(),
             merged.runs, path.string());
  return ReportFailures(merged.failed, merged.runs, path);
}

// A row's cell by its column's name, in a table read back (sweep --resume).
const std::string& Cell(const std::vector<std::string>& header,
                        const std::vector<std::string>& fields, const char* column) {
  return fields[static_cast<std::size_t>(std::find(header.begin(), header.end(), column) -
                                         header.begin())];
}

// Rise time, overshoot and settling time of every run against the first varied key: a few
// numbers per run, so it costs little whatever the size of the study.
struct SummaryFigure {
  Figure figure{
      "sweep_summary",
      {{"rise time (10-90 %)", "", "rise time (s)", {{"runs", {}, {}, true}}, false},
       {"overshoot", "", "overshoot (%)", {{"runs", {}, {}, true}}, false},
       {"settling time (2 %)", "", "settling time (s)", {{"runs", {}, {}, true}}, false}}};
  void Add(const SweepRow& row) {
    // Settled runs only: an oscillating run's rise and overshoot would pass for a step's.
    if (!row.metrics || row.values.empty() || (row.step && RunVerdict(row) != "settled")) return;
    Add(row.values[0],
        {row.metrics->rise_time_s, row.metrics->overshoot_percent, row.metrics->settling_time_s});
  }
  // A row read back from the table (sweep --resume): its verdict column, its metric cells. The
  // header's second column is the first varied key's, unless the study varies none.
  void Add(const std::vector<std::string>& header, const std::vector<std::string>& fields) {
    // Each cell checked finite by ResumeSweepTable: a subnormal reads, an empty cell is none.
    const auto number = [](const std::string& text) {
      double v = 0.0;
      return ParseFiniteNumber(text, v) ? std::optional<double>(v) : std::nullopt;
    };
    const std::string& verdict = Cell(header, fields, "verdict");
    const std::optional<double> x = number(fields[1]);
    if (header[1] == "rise_time_s" || !x || (!verdict.empty() && verdict != "settled")) return;
    Add(*x, {number(Cell(header, fields, "rise_time_s")),
             number(Cell(header, fields, "overshoot_percent")),
             number(Cell(header, fields, "settling_time_s"))});
  }
  void Add(double x, const std::array<std::optional<double>, 3>& y) {
    for (std::size_t i = 0; i < 3; ++i) {
      if (!y[i]) continue;
      figure.plots[i].series[0].x.push_back(x);
      figure.plots[i].series[0].y.push_back(*y[i]);
    }
  }
  bool empty() const {
    for (const Plot& p : figure.plots)
      if (!p.series[0].x.empty()) return false;
    return true;
  }
};

// A press cycle's numbers of a row, run here or read back from the table (sweep --resume).
PressPoint PressPointOf(const SweepRow& row) {
  if (!row.force || !row.force->press) return {};
  const ForceMetrics& f = *row.force;
  return {f.press->peak_force_n, f.press->worst_error_n, f.max_cap_pressure_pa,
          f.max_rod_pressure_pa, row.press_verdict};
}
PressPoint PressPointOf(const std::vector<std::string>& header,
                        const std::vector<std::string>& fields) {
  const auto number = [&](const char* column) {
    double v = 0.0;
    return ParseFiniteNumber(Cell(header, fields, column), v) ? std::optional<double>(v)
                                                              : std::nullopt;
  };
  return {number("press_peak_force_n"), number("press_worst_error_n"),
          number("max_cap_pressure_pa"), number("max_rod_pressure_pa"),
          Cell(header, fields, "press_verdict")};
}

// Press cycles: each run's external force (the workpiece's, and any other load's) over time,
// with the nominal setpoint's band.
Plot ForceResponses(const std::vector<std::string>& keys, const std::vector<SweepRow>& rows,
                    const std::optional<DwellWindow>& nominal) {
  Plot p{"external force of the press cycles", "time (s)", "force (kN)", {}, false};
  double t_end_s = 0.0;
  for (const SweepRow& row : rows) {
    if (!row.force || !row.force->press) continue;
    PlotSeries s{fmt::format("run {}", row.index), {}, {}};
    for (std::size_t k = 0; k < keys.size(); ++k)
      s.label += fmt::format(" {}={:.4g}", keys[k], row.values[k]);
    const auto t = row.signals.Column(signal_name::kTimeS),
               f = row.signals.Column(signal_name::kExternalForceN);
    s.x.assign(t.begin(), t.end());
    for (double v : f) s.y.push_back(v * 1e-3);
    if (!t.empty()) t_end_s = std::max(t_end_s, t.back());
    p.series.push_back(s);
  }
  if (nominal && !p.series.empty()) {
    const double high = (nominal->force_n + nominal->band_n) * 1e-3,
                 low = (nominal->force_n - nominal->band_n) * 1e-3;
    // Both edges as one line with a gap (a NaN) between them: one colour, one key.
    const double gap = std::numeric_limits<double>::quiet_NaN();
    p.series.push_back(
        {fmt::format("band {:g} +- {:g} N (nominal)", nominal->force_n, nominal->band_n),
         {0.0, t_end_s, gap, 0.0, t_end_s},
         {high, high, gap, low, low},
         false,
         LineDash::kDashed});
  }
  p.legend = p.series.size() <= 9;
  return p;
}

Figure ResponsesFigure(const std::vector<std::string>& keys, const std::vector<SweepRow>& rows,
                       const std::optional<DwellWindow>& nominal) {
  Figure family{"sweep_responses",
                {{fmt::format("responses of the sweep (first {} runs)", kPlottedResponses),
                  "time (s)",
                  "position (mm)",
                  {},
                  false}}};
  for (const SweepRow& row : rows) {
    PlotSeries s{fmt::format("run {}", row.index), {}, {}};
    for (std::size_t k = 0; k < keys.size(); ++k)
      s.label += fmt::format(" {}={:.4g}", keys[k], row.values[k]);
    const auto t = row.signals.Column(signal_name::kTimeS),
               y = row.signals.Column(signal_name::kPositionM);
    s.x.assign(t.begin(), t.end());
    for (double v : y) s.y.push_back(v * 1e3);
    family.plots[0].series.push_back(s);
  }
  family.plots[0].legend = family.plots[0].series.size() <= 8;
  if (Plot force = ForceResponses(keys, rows, nominal); !force.series.empty())
    family.plots.push_back(force);
  return family;
}

nlohmann::ordered_json RowJson(const std::vector<std::string>& keys, const SweepRow& r) {
  // Null where sweep.csv leaves the cell empty: no value, or one withheld as NaN.
  const auto or_null = [](const std::optional<double>& v) {
    return v && std::isfinite(*v) ? nlohmann::ordered_json(*v) : nlohmann::ordered_json(nullptr);
  };
  nlohmann::ordered_json row{{"run", r.index}};
  for (std::size_t k = 0; k < keys.size(); ++k) row[keys[k]] = r.values[k];
  row["ok"] = r.metrics.has_value();
  row["solver"] = r.solver;  // empty for a run refused before it started
  row["steps"] = r.steps;
  row["rhs_evaluations"] = r.rhs_evaluations;
  const std::string verdict = RunVerdict(r);
  row["verdict"] =
      verdict.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(verdict);
  row["oscillation_amplitude_m"] = r.metrics && r.metrics->oscillation
                                       ? nlohmann::ordered_json(r.metrics->oscillation->amplitude_m)
                                       : nlohmann::ordered_json(nullptr);
  row["oscillation_frequency_hz"] =
      r.metrics && r.metrics->oscillation
          ? nlohmann::ordered_json(r.metrics->oscillation->frequency_hz)
          : nlohmann::ordered_json(nullptr);
  row["pump_work_j"] = or_null(r.pump_work_j);
  // The chambers' and a press cycle's columns, null where sweep.csv leaves them empty.
  const std::optional<ForceMetrics>& f = r.force;
  const bool press = f && f->press;
  row["max_cap_pressure_pa"] = or_null(f ? std::optional(f->max_cap_pressure_pa) : std::nullopt);
  row["max_rod_pressure_pa"] = or_null(f ? std::optional(f->max_rod_pressure_pa) : std::nullopt);
  row["max_abs_piston_force_n"] =
      or_null(f ? std::optional(f->max_abs_piston_force_n) : std::nullopt);
  row["press_worst_error_n"] =
      or_null(press ? std::optional(f->press->worst_error_n) : std::nullopt);
  row["press_peak_force_n"] = or_null(press ? std::optional(f->press->peak_force_n) : std::nullopt);
  row["press_verdict"] = r.press_verdict.empty() ? nlohmann::ordered_json(nullptr)
                                                 : nlohmann::ordered_json(r.press_verdict);
  const std::string stop = StopName(r);
  row["stop"] = stop.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(stop);
  if (r.metrics) {
    // sweep.csv's metric columns, in its order.
    const RunMetrics& m = *r.metrics;
    row["rise_time_s"] = or_null(m.rise_time_s);
    row["settling_time_s"] = or_null(m.settling_time_s);
    row["overshoot_percent"] = or_null(m.overshoot_percent);
    row["steady_state_error_m"] = or_null(m.steady_state_error_m);
    row["peak_speed_m_s"] = or_null(m.peak_speed_m_s);
    row["max_abs_load_pressure_pa"] = or_null(m.max_abs_load_pressure_pa);
    row["final_position_m"] = or_null(m.final_position_m);
    row["rms_tracking_error_m"] = or_null(m.rms_tracking_error_m);
    row["max_tracking_error_m"] = or_null(m.max_tracking_error_m);
  } else {
    row["error"] = r.error;
  }
  return row;
}

// The study beside its interrupted table, and how much of the table was written out when last
// flushed: its bytes and their SHA-256, so that --resume trusts those bytes only as they were.
void WriteStudyPartial(const std::filesystem::path& dir, const SweepManifest& study,
                       const AtomicFile& table) {
  nlohmann::ordered_json j = ToJson(study);
  j["table"] = {{"bytes", table.bytes()}, {"sha256", table.sha256_so_far()}};
  WriteFileAtomically(dir / kStudyPartial, j.dump(2) + "\n");
}

// The complete rows of the sweep interrupted in `dir`, which must be this study's shard, as far as
// its last flush: an edited row, however well formed, is refused, not joined to the study.
ResumedTable Interrupted(const std::filesystem::path& dir, const SweepManifest& study,
                         const std::vector<std::string>& keys) {
  if (!std::filesystem::exists(dir / kTablePartial) ||
      !std::filesystem::exists(dir / kStudyPartial))
    throw std::invalid_argument(
        fmt::format("--resume: {} holds no interrupted sweep (no {} and {}): run without --resume",
                    dir.string(), kTablePartial, kStudyPartial));
  const std::string partial = (dir / kStudyPartial).string();
  const std::string study_text = ReadWholeFile(partial);
  const SweepManifest was = ParseSweepManifest(study_text, partial);
  if (was.identity != study.identity || was.shard_index != study.shard_index ||
      was.shard_count != study.shard_count || was.runs_total != study.runs_total)
    throw std::invalid_argument(fmt::format(
        "--resume: the sweep interrupted in {} is another study (scenario, varied keys, draws or "
        "shard differ): give the same arguments, or run without --resume to start afresh",
        dir.string()));
  const std::string table = ReadWholeFile(dir / kTablePartial);
  // Before its first flush the table holds nothing to keep.
  long long flushed = 0;
  std::string flushed_sha256;
  try {
    const nlohmann::ordered_json j = nlohmann::ordered_json::parse(study_text);
    if (j.contains("table")) {
      flushed = j.at("table").at("bytes").get<long long>();
      flushed_sha256 = j.at("table").at("sha256").get<std::string>();
    }
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(fmt::format("--resume: {}: {}", partial, e.what()));
  }
  bool sound = flushed >= 0 && flushed <= static_cast<long long>(table.size());
  const std::string_view kept =
      sound ? std::string_view(table).substr(0, static_cast<std::size_t>(flushed)) : "";
  if (sound && flushed > 0) {
    Sha256 digest;
    digest.Update(kept);
    sound = digest.Hex() == flushed_sha256;
  }
  if (!sound)
    throw std::invalid_argument(fmt::format(
        "--resume: {}: its first {} bytes are not the ones the sweep wrote ({}): edited or "
        "damaged; remove {} and {} to start afresh",
        (dir / kTablePartial).string(), flushed, partial, kTablePartial, kStudyPartial));
  try {
    return ResumeSweepTable(kept, keys, study.shard_index - 1, study.shard_count);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(
        fmt::format("--resume: {}: {}", (dir / kTablePartial).string(), e.what()));
  }
}

int Run(SweepCliOptions o) {
  if (!o.merge.empty()) return Merge(o);
  const std::string text = o.scenario.empty() ? std::string() : ReadScenarioText(o.scenario);
  const std::string file = o.scenario.empty() ? "default scenario" : o.scenario;
  const toml::table base = ParseToml(text, file);
  for (const std::string& v : o.vary) {
    const auto [key, values] = KeyValue("--vary", v);
    o.sweep.grid.push_back({key, ParseGrid("--vary " + key, values)});
  }
  for (const std::string& s : o.spread) {
    const auto [key, value] = KeyValue("--spread", s);
    // REL, or REL:SHAPE (0.3:lognormal).
    const std::size_t colon = value.find(':');
    const std::vector<double> rel = ParseNumbers("--spread " + key, value.substr(0, colon));
    if (rel.size() != 1)
      throw std::invalid_argument(fmt::format("--spread {}: one number, REL or REL:SHAPE", s));
    o.sweep.spreads.push_back({key, rel[0],
                               colon == std::string::npos
                                   ? SpreadShape::kNormal
                                   : ParseSpreadShape("--spread " + key, value.substr(colon + 1))});
  }
  if (!o.shard.empty())
    std::tie(o.sweep.shard_index, o.sweep.shard_count) = ParseShard("--shard", o.shard);
  if (o.plot != "none" && o.plot != "summary" && o.plot != "all")
    throw std::invalid_argument(fmt::format("--plot {}: allowed: none, summary, all", o.plot));
  // Said by the sweep, with what to do, not as CLI11's exit 108.
  if (o.resume && o.json)
    throw std::invalid_argument(
        "--resume with --json: the rows already in the table are kept as sweep.csv's text, not as "
        "results to print again; resume without --json and read sweep.csv (every row, the same "
        "bytes as an uninterrupted run's)");
  if (o.resume && o.plot == "all")
    throw std::invalid_argument(
        "--resume with --plot all: the responses of runs already in the table are not kept; "
        "give --plot summary or none");
  const bool plot = o.sweep.shard_count == 1 && o.plot != "none";
  o.sweep.keep_signals_of_first = plot && o.plot == "all" ? kPlottedResponses : 0;
  const SweepPlan plan(base, file, o.sweep);  // every key checked before anything is written

  SweepManifest manifest;
  manifest.identity = {
      {"scenario", text},          {"vary", o.vary},     {"monte_carlo", o.sweep.monte_carlo},
      {"seed", o.sweep.seed},      {"spread", o.spread}, {"redesign", o.sweep.redesign},
      {"corners", o.sweep.corners}};
  manifest.shard_index = o.sweep.shard_index;
  manifest.shard_count = o.sweep.shard_count;
  manifest.runs_total = plan.size();

  const OutputFolder folder(o.out, "sweep",
                            o.resume ? std::vector<std::string>{kTablePartial, kStudyPartial}
                                     : std::vector<std::string>{});
  const std::filesystem::path& dir = folder.dir();
  const std::filesystem::path path = dir / "sweep.csv";
  if (!o.resume && std::filesystem::exists(dir / kTablePartial))
    throw std::invalid_argument(fmt::format(
        "{}: the folder holds an interrupted sweep ({}): continue it with --resume, or remove {} "
        "and {} to start another there",
        dir.string(), kTablePartial, kTablePartial, kStudyPartial));
  const ResumedTable resumed = o.resume ? Interrupted(dir, manifest, plan.keys()) : ResumedTable{};
  RunFiles files(dir);
  AtomicFile& table = files.Add(
      "sweep.csv", std::make_unique<AtomicFile>(path, dir / kTablePartial, resumed.bytes));
  WriteStudyPartial(dir, manifest, table);
  if (resumed.bytes == 0) table.Write(SweepHeader(plan.keys()));
  o.sweep.resume_after = static_cast<long>(resumed.rows.size());
  SummaryFigure summary;
  const std::optional<DwellWindow> nominal_dwell =
      plot ? PressDwell(OverrideScenario(base, file, {})) : std::nullopt;
  PressSummaryFigure press_summary(nominal_dwell);
  std::vector<SweepRow> responses;
  nlohmann::ordered_json json = nlohmann::ordered_json::array();
  const auto start = std::chrono::steady_clock::now();
  ProgressLine progress("sweep", o.quiet, o.progress_every_s);
  const long shard_runs = (plan.size() - o.sweep.shard_index + o.sweep.shard_count) /
                          o.sweep.shard_count;  // the runs i with i % N == K - 1
  long finished = 0, warned = 0;
  std::map<std::string, long> verdicts;        // RunVerdict's kinds, counted for the summary
  std::map<std::string, long> press_verdicts;  // a press cycle's, likewise
  std::string first_warning;
  long resumed_failed = 0;
  for (const std::vector<std::string>& fields : resumed.rows) {
    const std::string& verdict = Cell(resumed.header, fields, "verdict");
    const std::string& press = Cell(resumed.header, fields, "press_verdict");
    ++verdicts[verdict];
    if (!press.empty()) ++press_verdicts[press];
    resumed_failed += verdict == "failed";
    summary.Add(resumed.header, fields);
    if (double x = 0.0; resumed.header[1] != "rise_time_s" && ParseFiniteNumber(fields[1], x))
      press_summary.Add(x, PressPointOf(resumed.header, fields));
  }
  finished = o.sweep.resume_after;
  auto flushed = start;
  SweepSummary done = RunSweep(base, file, plan, o.sweep, [&](SweepRow& row) {
    progress.Count(++finished, shard_runs, "runs");
    table.Write(SweepRowCsv(row));
    // A study stopped half-way leaves the rows it finished, all but the last quarter second's:
    // a flush per row would cost a system call per run.
    if (const auto now = std::chrono::steady_clock::now(); now - flushed > kFlushEvery) {
      table.Flush();
      WriteStudyPartial(dir, manifest, table);
      flushed = now;
    }
    if (o.json) json.push_back(RowJson(plan.keys(), row));
    if (!row.warnings.empty() && warned++ == 0)
      first_warning = fmt::format("run {}: {}", row.index, row.warnings.front());
    ++verdicts[RunVerdict(row)];
    if (!row.press_verdict.empty()) ++press_verdicts[row.press_verdict];
    summary.Add(row);
    if (!row.values.empty()) press_summary.Add(row.values[0], PressPointOf(row));
    if (row.index < o.sweep.keep_signals_of_first && row.metrics)
      responses.push_back(std::move(row));
  });
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  progress.Finish(shard_runs > 0 ? static_cast<double>(finished) / shard_runs : 1.0,
                  fmt::format("{}/{} runs", finished, shard_runs),
                  PerSecond(static_cast<double>(finished), progress.elapsed_s(), "runs"));
  done.runs += o.sweep.resume_after;
  done.failed += resumed_failed;
  manifest.runs = done.runs;
  manifest.failed = done.failed;
  files.Add("sweep.json").Write(ToJson(manifest).dump(2) + "\n");
  // The earlier sweep's figures go with its table: they would pass for this one's.
  for (const char* stem : {"sweep_summary", "sweep_responses"})
    for (const char* ext : {".svg", ".png"}) files.Remove(stem + std::string(ext));
  const nlohmann::ordered_json identity{
      {"command", "sweep"},
      {"sweep", manifest.identity},
      {"shard", {{"index", manifest.shard_index}, {"count", manifest.shard_count}}}};
  files.Commit(identity);
  std::filesystem::remove(dir / kStudyPartial);
  std::vector<Figure> figures;
  // Press cycles have no step to summarize: their panels instead, or after a step's.
  if (plot && (!summary.empty() || !press_summary.empty())) {
    Figure f = summary.figure;
    if (summary.empty()) f.plots.clear();
    if (!press_summary.empty())
      for (const Plot& p : press_summary.Plots(plan.keys().front())) f.plots.push_back(p);
    for (Plot& p : f.plots) p.x_label = plan.keys().front();
    figures.push_back(f);
  }
  if (!responses.empty()) figures.push_back(ResponsesFigure(plan.keys(), responses, nominal_dwell));
  // Committed after the table, as files of the same run: a figure that fails (no gnuplot, an
  // interrupt) costs the figures, never the study's table.
  if (!figures.empty()) {
    progress.Stage("drawing the figures");
    RunFiles drawn(dir);
    RenderFigures(figures, drawn);
    drawn.Commit(identity);
  }
  progress.Clear();
  // What simulate warns of, once for the study: rows that hold values the run did not use (a
  // gain the firmware dropped, a command the valve clipped).
  // Of the runs this invocation ran: a resumed table's earlier rows keep no warnings.
  const long ran_ok = (done.runs - o.sweep.resume_after) - (done.failed - resumed_failed);
  if (warned > 0)
    std::fprintf(stderr,
                 "hydroservo: warning: %ld of the %ld run(s) that %s have a warning `simulate` "
                 "gives (the table holds the values as asked); %s\n",
                 warned, ran_ok, o.resume ? "this resume ran and finished" : "finished",
                 first_warning.c_str());

  // A limit cycle is no success, though the run finished: said on stderr, --json or not.
  if (verdicts.count("oscillating"))
    std::fprintf(stderr,
                 "hydroservo: warning: %ld of the %ld run(s) end in a sustained oscillation "
                 "(verdict \"oscillating\" in %s, with its amplitude and frequency)\n",
                 verdicts.at("oscillating"), done.runs, path.string().c_str());
  if (o.json) {
    std::puts(json.dump(2).c_str());
  } else {
    fmt::print(
        "hydroservo sweep: {} run(s), {} failed, {:.3f} s wall on {} job(s) ({:.1f} runs/s)\n",
        done.runs, done.failed, wall_s, o.sweep.jobs,
        static_cast<double>(done.runs - o.sweep.resume_after) / wall_s);
    std::string kinds;
    for (const char* kind : {"settled", "oscillating", "unsettled", "failed"})
      if (verdicts.count(kind)) kinds += fmt::format(", {} {}", verdicts.at(kind), kind);
    if (!kinds.empty()) fmt::print("  step responses:{}\n", kinds.substr(1));
    std::string presses;
    for (const char* kind : {"held", "not_held", "not_reached"})
      if (press_verdicts.count(kind))
        presses += fmt::format(", {} {}", press_verdicts.at(kind), kind);
    if (!presses.empty()) fmt::print("  press cycles:{}\n", presses.substr(1));
    fmt::print("  controller: {}\n",
               o.sweep.redesign ? "designed for each run's own plant (--redesign)"
                                : "designed once, on the nominal scenario; the runs change the "
                                  "plant under it (--redesign designs per run)");
    fmt::print("  wrote {} and {}\n", path.string(), (dir / "sweep.json").string());
  }
  return ReportFailures(done.failed, done.runs, path);
}

}  // namespace

void AddSweepCommand(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<SweepCliOptions>();
  o->sweep.jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  CLI::App* cmd =
      app.add_subcommand("sweep", "parameter study: a grid or Monte Carlo, in parallel");
  cmd->add_option("scenario", o->scenario, "scenario file (TOML); none: the built-in default");
  cmd->add_option("--vary", o->vary,
                  "KEY=LO:HI:N (N values from LO to HI, both included) or KEY=V1,V2,..., in the "
                  "key's unit (plant.mass_kg: kg); repeat for a grid of several keys");
  cmd->add_option("--monte-carlo", o->sweep.monte_carlo, "number of random draws");
  // CLI11 wraps "-1" into 2^64 - 1 for an unsigned option: refuse a sign instead.
  cmd->add_option("--seed", o->sweep.seed, "seed of the draws (0 to 2^64 - 1)")
      ->check(CLI::Validator(
          [](const std::string& text) {
            return text.find('-') == std::string::npos
                       ? std::string()
                       : "must be a whole number from 0 to 2^64 - 1, not " + text;
          },
          "", "no sign"))
      ->capture_default_str();
  cmd->add_option("--spread", o->spread,
                  "KEY=REL[:SHAPE]: relative standard deviation of KEY about its value (0.1 = "
                  "10 %); SHAPE normal (default), truncated_normal (within 3 sigma), uniform "
                  "(REL: the half width) or lognormal (never changes sign)");
  cmd->add_flag("--corners", o->sweep.corners,
                "instead of random draws, the 2^k worst-case corners: each --spread key at its "
                "value times (1 +- REL)");
  cmd->add_option("--jobs", o->sweep.jobs, "threads (default: all cores)");
  cmd->add_flag("--redesign", o->sweep.redesign,
                "design the controller for each run's perturbed plant (default: once, on the "
                "nominal scenario, as a robustness study needs)");
  cmd->add_option("--shard", o->shard, "K/N: run only the K-th of N disjoint slices");
  cmd->add_option("--merge", o->merge, "join the sweep.csv of these shard folders");
  cmd->add_option("--out", o->out, "output folder")->capture_default_str();
  cmd->add_option(
         "--plot", o->plot,
         "none; summary: rise, overshoot and settling of every run against the first "
         "key (press cycles: peak force and force error with the setpoint band, "
         "chamber peaks, verdict counts); all: also the responses of the first 20 runs (press "
         "cycles: their external force with the setpoint band too)")
      ->capture_default_str();
  cmd->add_flag("--json", o->json, "print the rows as JSON")->excludes("--merge");
  cmd->add_flag("--resume", o->resume,
                "continue the sweep interrupted in --out from its complete rows (the same "
                "arguments): the table comes out as an uninterrupted run's")
      ->excludes("--merge");
  AddQuietFlag(*cmd, o->quiet);
  AddProgressOption(*cmd, o->progress_every_s);
  cmd->callback([o, &exit_code] { exit_code = Run(*o); });
}

}  // namespace hydroservo::cli
