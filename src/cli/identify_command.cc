#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "cli/format.h"
#include "cli/progress.h"
#include "identification/discrete_fit.h"
#include "identification/identify.h"
#include "identification/model_checks.h"
#include "identification/order_selection.h"
#include "io/number_text.h"
#include "io/output_file.h"
#include "io/record_csv.h"
#include "linear/frequency_response.h"

namespace hydroservo::cli {
namespace {

using Json = nlohmann::ordered_json;

struct IdentifyCliOptions {
  std::vector<std::string> files;
  RecordColumns columns;
  std::string time_unit;  // empty: from the header
  std::string detrend = "initial";
  std::string method = "auto";
  std::string delay = "0";  // seconds, or auto
  std::string discrete;     // arx or oe: a discrete-time model instead
  DiscreteOrders discrete_orders;
  double max_delay_s = 0.05;
  std::optional<double> skip_s;
  std::string validate;
  std::string bode_file = "identify_bode.csv";
  std::string order;         // N, or LOW:HIGH for a choice by AIC
  bool quiet = false;        // no progress line on a terminal
  int progress_every_s = 0;  // --progress: a line every so many seconds, 0 none
  ModelStructure structure;  // its den_order set from `order`
  bool json = false;
  bool strict = false;
};

// The measured phase on the branch nearest the model's, so the two columns read alike.
double NearestBranchDeg(double measured_deg, double model_deg) {
  return measured_deg - 360.0 * std::round((measured_deg - model_deg) / 360.0);
}

// Refuses an output file that cannot be written before minutes of fitting, not after.
std::string BodeCsv(const IdentifyResult& result, const TransferFunction& model) {
  // The model's response with its dead time e^{-jwT}.
  const auto response = [&](double w) {
    return model.FrequencyResponse(w) * std::polar(1.0, -w * result.delay_s);
  };
  std::string csv =
      "frequency_rad_s,measured_magnitude_db,measured_phase_deg,model_magnitude_db,"
      "model_phase_deg,distortion_percent\n";
  for (const FrfPoint& p : result.frf) {
    const double model_phase =
        PhaseDeg(model, p.frequency_rad_s) - p.frequency_rad_s * result.delay_s * 180.0 / M_PI;
    csv += fmt::format(
        "{},{},{},{},{},{}\n", p.frequency_rad_s, 20 * std::log10(std::abs(p.response)),
        NearestBranchDeg(std::arg(p.response) * 180 / M_PI, model_phase),
        20 * std::log10(std::abs(response(p.frequency_rad_s))), model_phase, p.distortion_percent);
  }
  return csv;
}

Json RecordJson(const std::string& file, const RecordReport& r) {
  const Linearity& lin = r.linearity;
  return {
      {"file", file},
      {"fit_percent", r.fit_percent},
      {"removed",
       {{"input_offset", r.removed.input_offset},
        {"output_offset", r.removed.output_offset},
        {"output_slope_per_s", r.removed.output_slope_per_s}}},
      {"estimated_input_offset", r.start.input_offset},
      {"estimated_initial_output", r.start.initial_output},
      {"distortion_percent", lin.defined ? Json(lin.distortion_percent) : Json(nullptr)},
      {"noise_percent",
       lin.defined && std::isfinite(lin.noise_percent) ? Json(lin.noise_percent) : Json(nullptr)},
      {"distortion_undefined_because", lin.defined ? Json(nullptr) : Json(lin.why_undefined)}};
}

void PrintRecord(const std::string& file, const RecordReport& r, const RecordColumns& c) {
  fmt::print(
      "    {}: fit {:.2f} %; removed {} {:.6g}, {} {:.6g} + {:.6g}/s; "
      "estimated input offset {:.6g}, initial output {:.6g}\n",
      file, r.fit_percent, c.input, r.removed.input_offset, c.output, r.removed.output_offset,
      r.removed.output_slope_per_s, r.start.input_offset, r.start.initial_output);
  const Linearity& lin = r.linearity;
  if (!lin.defined) {
    fmt::print("      distortion not defined: {}\n", lin.why_undefined);
    return;
  }
  fmt::print(
      "      distortion {:.3g} % at the non-excited lines, noise {} on the excited ones "
      "({} period(s) of {:g} s): {}\n",
      lin.distortion_percent,
      std::isfinite(lin.noise_percent) ? fmt::format("{:.3g} %", lin.noise_percent)
                                       : std::string("unknown (one period)"),
      lin.periods, lin.period_s,
      lin.distortion_percent < 1.0 ? "close to linear" : "visibly nonlinear");
}

// --order N or LOW:HIGH, each a whole number from 1 to the fit's kMaxDenominatorOrder.
std::pair<int, int> ParseOrders(const std::string& text) {
  const auto colon = text.find(':');
  const auto whole = [&](const std::string& part) {
    std::size_t used = 0;
    int v = 0;
    try {
      v = std::stoi(part, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != part.size() || v < 1 || v > kMaxDenominatorOrder)
      throw std::invalid_argument(
          fmt::format("--order {}: give a denominator order N or a range LOW:HIGH, whole numbers "
                      "from 1 to {}",
                      text, kMaxDenominatorOrder));
    return v;
  };
  if (colon == std::string::npos) return {whole(text), whole(text)};
  const int low = whole(text.substr(0, colon)), high = whole(text.substr(colon + 1));
  if (low > high)
    throw std::invalid_argument(fmt::format("--order {}: LOW must not exceed HIGH", text));
  return {low, high};
}

// --delay-s T: a time in seconds (auto is taken before).
double ParseDelay(const std::string& text) {
  double v = 0.0;
  if (!ParseFiniteNumber(text, v) || !(v >= 0.0))
    throw std::invalid_argument(
        fmt::format("--delay-s {}: give a dead time >= 0 in seconds, or auto", text));
  return v;
}

void PrintOrderChoices(const OrderSelection& selection) {
  fmt::print("  orders     poles zeros   fit (%)  validation (%)          AIC\n");
  for (std::size_t i = 0; i < selection.candidates.size(); ++i) {
    const OrderCandidate& c = selection.candidates[i];
    fmt::print("             {:>5} {:>5} {:>9.2f} {:>15} {:>12.1f}{}\n", c.structure.den_order,
               c.structure.num_order, c.fit_percent,
               c.validation_fit_percent ? fmt::format("{:.2f}", *c.validation_fit_percent)
                                        : std::string("-"),
               c.aic, i == selection.recommended ? "  <- recommended (lowest AIC)" : "");
  }
}

// --discrete: the records (detrended as asked) fitted by ARX or OE in discrete time.
int RunDiscrete(const IdentifyCliOptions& o, const std::vector<IoRecord>& records) {
  if (!o.order.empty() || !o.validate.empty() || o.delay != "0")
    throw std::invalid_argument(
        "--discrete fits its own orders and delay (--na, --nb, --nk): leave out --order, "
        "--delay-s and --validate");
  const DiscreteModel kind = ParseDiscreteModel(o.discrete);
  const DetrendMode detrend = ParseDetrendMode(o.detrend);
  std::vector<IoRecord> detrended = records;
  for (IoRecord& r : detrended) Detrend(r, detrend);
  ProgressLine progress("identify", o.quiet, o.progress_every_s);
  progress.Stage(fmt::format("fitting the discrete {} model", o.discrete));
  const DiscreteFit fit = FitDiscrete(detrended, kind, o.discrete_orders);
  progress.Clear();
  const DiscreteOrders& d = o.discrete_orders;
  if (o.json) {
    Json j;
    j["discrete"] = o.discrete;
    j["na"] = d.na, j["nb"] = d.nb, j["nk"] = d.nk;
    j["sample_time_s"] = fit.model.sample_time_s();
    j["numerator"] = fit.model.num().coefficients();
    j["denominator"] = fit.model.den().coefficients();
    j["fit_percent_per_record"] = fit.fit_percent;
    j["continuous"] = nullptr;
    if (fit.continuous)
      j["continuous"] = {{"numerator", fit.continuous->Normalized().num().coefficients()},
                         {"denominator", fit.continuous->Normalized().den().coefficients()}};
    j["no_continuous_because"] = fit.continuous ? Json(nullptr) : Json(fit.no_continuous_because);
    std::puts(j.dump(2).c_str());
    return 0;
  }
  fmt::print("hydroservo identify: {} record(s), discrete {} with na = {}, nb = {}, nk = {}\n",
             records.size(), o.discrete == "arx" ? "ARX" : "output error", d.na, d.nb, d.nk);
  fmt::print("  model      {}\n", fit.model.ToString());
  fmt::print("  poles      {} (z)\n", FormatRoots(fit.model.Poles()));
  if (fit.continuous) {
    fmt::print("  continuous {} (the zero-order hold's inverse)\n",
               fit.continuous->Normalized().ToString());
    fmt::print("  poles      {} (s)\n", FormatRoots(fit.continuous->Poles()));
  } else {
    fmt::print("  continuous none: {}\n", fit.no_continuous_because);
  }
  for (std::size_t i = 0; i < records.size(); ++i)
    fmt::print("    {}: fit {:.2f} % (simulated from rest, detrend {})\n", o.files[i],
               fit.fit_percent[i], o.detrend);
  if (fit.status && !Converged(*fit.status))
    fmt::print(stderr,
               "hydroservo: warning: the output-error fit {}: the model is its last iterate, not "
               "a converged minimum\n",
               Describe(*fit.status));
  for (std::size_t i = 0; i < records.size(); ++i)
    if (!(fit.fit_percent[i] > 0.0))
      fmt::print(stderr,
                 "hydroservo: warning: {}: the model does not simulate the record (fit {:.4g} %): "
                 "ARX's equation error weighs the fast end at a high sample rate; try --discrete "
                 "oe, other orders, or a continuous fit (--order)\n",
                 o.files[i], fit.fit_percent[i]);
  return 0;
}

int Run(const IdentifyCliOptions& o) {
  // Everything a user can get wrong is checked before the fit.
  IdentifyOptions options{o.structure, o.skip_s, ParseDetrendMode(o.detrend),
                          ParseIdentifyMethod(o.method)};
  if (o.discrete.empty() && o.order.empty())
    throw std::invalid_argument("--order is required (or --discrete arx|oe with --na, --nb, --nk)");
  if (o.discrete.empty()) options.structure.den_order = ParseOrders(o.order).second;
  if (o.delay == "auto") {
    options.estimate_delay = true;
  } else {
    options.delay_s = ParseDelay(o.delay);
  }
  options.max_delay_s = o.max_delay_s;
  options.Validate();
  RecordColumns columns = o.columns;
  if (!o.time_unit.empty()) columns.time_unit = ParseTimeUnit(o.time_unit);
  // Held from before the fit: a folder that cannot take the file is refused first.
  OutputFile bode_file(o.bode_file, "identify");
  const std::size_t min_samples = 10 * static_cast<std::size_t>(options.structure.parameters());
  std::vector<IoRecord> records;
  std::vector<std::string> notes;
  for (const std::string& f : o.files) {
    // A record of a run that did not finish committing, or edited since, is refused as read.
    RecordFile read = ReadRecord(f, columns, min_samples);
    if (!read.notes.empty()) notes.push_back(f + ": " + read.notes);
    records.push_back(std::move(read.record));
  }
  if (!o.discrete.empty()) {
    for (const std::string& n : notes) fmt::print(stderr, "hydroservo: note: {}\n", n);
    return RunDiscrete(o, records);
  }
  std::optional<IoRecord> validation;
  if (!o.validate.empty()) {
    RecordFile read = ReadRecord(o.validate, columns, min_samples);
    if (!read.notes.empty()) notes.push_back(o.validate + ": " + read.notes);
    validation = std::move(read.record);
  }

  // One fit per order of the range, each with the zeros asked for (at most order - 1); the
  // lowest AIC is recommended and reported in full.
  const auto [low_order, high_order] = ParseOrders(o.order);
  ProgressLine progress("identify", o.quiet, o.progress_every_s);
  const OrderSelection selection = SelectOrderByAic(
      records, validation, options, low_order, high_order, [&](int n, int index, int count) {
        progress.Stage(count == 1
                           ? fmt::format("fitting order {}", n)
                           : fmt::format("fitting order {} ({} of {})", n, index + 1, count));
      });
  progress.Clear();
  const IdentifyResult& result = selection.result;
  if (!result.decimation_note.empty()) notes.push_back(result.decimation_note);
  options = selection.options;
  const std::vector<OrderCandidate>& choices = selection.candidates;
  const TransferFunction model = result.model.Normalized();
  const double fit = result.mean_fit_percent();
  std::optional<RecordReport> validation_report;
  if (validation) validation_report = ValidateOn(model, *validation, options);
  const std::optional<double> validation_fit =
      validation_report ? std::optional<double>(validation_report->fit_percent) : std::nullopt;
  std::vector<std::string> warnings = result.warnings;
  for (std::string& w : CheckModel(model, options.structure, fit, validation_fit))
    warnings.push_back(std::move(w));
  if (o.skip_s && result.time_domain)
    warnings.push_back(
        "--skip-s applies to the frequency estimates only; the time-domain fit used every sample "
        "(from each record's estimated start)");

  // The model first: a file that cannot be written must not take it with it.
  if (o.json) {
    Json j;
    j["numerator"] = model.num().coefficients();
    j["denominator"] = model.den().coefficients();
    Json poles = Json::array();
    for (const Complex& p : model.Poles()) poles.push_back({p.real(), p.imag()});
    j["poles"] = poles;
    j["fit_percent"] = fit;
    Json per_record = Json::array();
    for (const RecordReport& r : result.records) per_record.push_back(r.fit_percent);
    j["fit_percent_per_record"] = per_record;
    j["validation_fit_percent"] = validation_fit ? Json(*validation_fit) : Json(nullptr);
    j["detrend"] = o.detrend;
    Json recs = Json::array();
    for (std::size_t i = 0; i < records.size(); ++i)
      recs.push_back(RecordJson(o.files[i], result.records[i]));
    j["records"] = recs;
    j["validation"] =
        validation_report ? RecordJson(o.validate, *validation_report) : Json(nullptr);
    // The output-error fit's start, from the frequency or the time domain as `method` says.
    j["start"] = {
        {"method", result.time_domain ? "time" : "frequency"},
        {"why_time_domain",
         result.time_domain_reason.empty() ? Json(nullptr) : Json(result.time_domain_reason)},
        {"numerator", result.output_error_start.Normalized().num().coefficients()},
        {"denominator", result.output_error_start.Normalized().den().coefficients()},
        {"reflected_unstable_poles", result.reflected_start_poles}};
    j["output_error_iterations"] = result.output_error_iterations;
    j["delay_s"] = result.delay_s;
    j["delay_samples"] = result.delay_samples;
    j["decimation"] = result.decimation;
    if (choices.size() > 1) {
      Json table = Json::array();
      for (std::size_t i = 0; i < choices.size(); ++i) {
        const OrderCandidate& c = choices[i];
        table.push_back(
            {{"poles", c.structure.den_order},
             {"zeros", c.structure.num_order},
             {"fit_percent", c.fit_percent},
             {"validation_fit_percent",
              c.validation_fit_percent ? Json(*c.validation_fit_percent) : Json(nullptr)},
             {"aic", c.aic},
             {"recommended", i == selection.recommended}});
      }
      j["order_selection"] = table;
    }
    j["notes"] = notes;
    j["warnings"] = warnings;
    std::puts(j.dump(2).c_str());
  } else {
    fmt::print("hydroservo identify: {} record(s), {} frequency point(s), {} zeros / {} poles{}\n",
               records.size(), result.frf.size(), options.structure.num_order,
               options.structure.den_order, options.structure.integrator ? " (one at s = 0)" : "");
    if (choices.size() > 1) PrintOrderChoices(selection);
    for (const std::string& n : notes) fmt::print("  note       {}\n", n);
    fmt::print("  model      {}\n", model.ToString());
    fmt::print("  num        {}\n", fmt::join(model.num().coefficients(), " "));
    fmt::print("  den        {}\n", fmt::join(model.den().coefficients(), " "));
    fmt::print("  poles      {}\n", FormatRoots(model.Poles()));
    if (options.estimate_delay || result.delay_samples > 0)
      fmt::print("  delay      {:g} s ({} sample(s){}): the model is G(s) e^(-s {:g})\n",
                 result.delay_s, result.delay_samples,
                 options.estimate_delay
                     ? fmt::format(", estimated in [0, {:g}] s", options.max_delay_s)
                     : std::string(", the given delay to whole samples"),
                 result.delay_s);
    if (result.time_domain)
      fmt::print("  start      time domain (SRIVC, any input){}\n",
                 result.time_domain_reason.empty() ? std::string(" (--method time)")
                                                   : ": " + result.time_domain_reason);
    else
      fmt::print("  start      frequency response at the excited lines (a periodic input)\n");
    if (result.reflected_start_poles > 0)
      fmt::print(
          "  start      {} unstable pole(s) of the frequency-domain fit reflected into the "
          "left half-plane before the output-error fit\n",
          result.reflected_start_poles);
    fmt::print(
        "  fit        {:.2f} % on the estimation data (mean of {} record(s), each from its "
        "estimated start)\n",
        fit, result.records.size());
    if (validation_fit) fmt::print("  validation {:.2f} % on {}\n", *validation_fit, o.validate);
    fmt::print("  records    detrend {}\n", o.detrend);
    for (std::size_t i = 0; i < records.size(); ++i)
      PrintRecord(o.files[i], result.records[i], columns);
    if (validation_report) PrintRecord(o.validate, *validation_report, columns);
  }
  for (const std::string& w : warnings)
    std::fprintf(stderr, "hydroservo: warning: %s\n", w.c_str());

  bode_file.Commit(BodeCsv(result, model), {{"command", "identify"}, {"records", o.files}});
  if (!o.json) fmt::print("  wrote {} (measured points and model)\n", o.bode_file);
  if (o.strict && !warnings.empty()) {
    std::fprintf(stderr, "hydroservo: error: --strict: %zu warning(s)\n", warnings.size());
    return 2;
  }
  return 0;
}

}  // namespace

void AddIdentifyCommand(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<IdentifyCliOptions>();
  CLI::App* cmd = app.add_subcommand(
      "identify", "fit a continuous transfer function to recorded input-output data");
  cmd->add_option("data", o->files, "CSV files with a time, an input and an output column")
      ->required();
  cmd->add_option("--order", o->order,
                  "denominator order, the integrator included (eq. 11: 3 with --integrator), or "
                  "a range LOW:HIGH: each fitted, the lowest AIC recommended and reported");
  cmd->add_option("--zeros", o->structure.num_order, "numerator order")->capture_default_str();
  cmd->add_flag("--integrator", o->structure.integrator, "a known pole at s = 0");
  cmd->add_option("--time", o->columns.time,
                  "time column, its header text as written or without its unit")
      ->capture_default_str();
  cmd->add_option("--time-unit", o->time_unit,
                  "s or ms; default: the unit the time header states ([ms], (s), _ms, _s), else s");
  cmd->add_option("--input", o->columns.input, "input column")->capture_default_str();
  cmd->add_option("--output", o->columns.output, "output column")->capture_default_str();
  cmd->add_option("--detrend", o->detrend,
                  "none, initial (the output less its first sample: a record from rest), mean or "
                  "linear (both columns)")
      ->capture_default_str();
  cmd->add_option("--method", o->method,
                  "how the fit starts: frequency (periodic excitation: sine tests, multisines, "
                  "chirps), time (SRIVC: any input, steps, logs, closed-loop records), or auto "
                  "(frequency for periodic inputs, else both and the better fit)")
      ->capture_default_str();
  cmd->add_option("--delay-s", o->delay,
                  "the input's dead time (s, rounded to whole samples), or auto: estimated in "
                  "[0, --max-delay-s]")
      ->capture_default_str();
  cmd->add_option("--max-delay-s", o->max_delay_s, "the range --delay-s auto searches (s)")
      ->capture_default_str();
  cmd->add_option("--discrete", o->discrete,
                  "arx or oe: a discrete-time model A(q) y = B(q) u(t - nk) (arx) or y = B(q) / "
                  "F(q) u(t - nk) (oe), with its continuous equivalent when one exists");
  cmd->add_option("--na", o->discrete_orders.na, "--discrete: poles (A or F)")
      ->capture_default_str();
  cmd->add_option("--nb", o->discrete_orders.nb, "--discrete: coefficients of B")
      ->capture_default_str();
  cmd->add_option("--nk", o->discrete_orders.nk, "--discrete: delay in samples")
      ->capture_default_str();
  cmd->add_option("--validate", o->validate,
                  "validation record: fit % of the model from its estimated start");
  cmd->add_option("--skip-s", o->skip_s,
                  "transient left out of the frequency estimates (s, >= 0); default: a fifth, "
                  "<= 2 s");
  cmd->add_option("--bode-file", o->bode_file, "where the Bode comparison goes")
      ->capture_default_str();
  cmd->add_flag("--json", o->json, "print JSON");
  AddQuietFlag(*cmd, o->quiet);
  AddProgressOption(*cmd, o->progress_every_s);
  cmd->add_flag("--strict", o->strict, "exit with code 2 when the model draws a warning");
  cmd->callback([o, &exit_code] { exit_code = Run(*o); });
}

}  // namespace hydroservo::cli
