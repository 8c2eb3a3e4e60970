#include <cmath>
#include <complex>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "cli/format.h"
#include "identification/identify.h"
#include "io/atomic_file.h"
#include "linear/frequency_response.h"

namespace hydroservo::cli {
namespace {

using Json = nlohmann::ordered_json;

struct IdentifyCliOptions {
  std::vector<std::string> files;
  std::string input = "command_v";
  std::string output = "position_m";
  std::string validate;
  std::string bode_file = "identify_bode.csv";
  IdentifyOptions identify;
  bool json = false;
};

// The measured phase on the branch nearest the model's, so the two columns read alike.
double NearestBranchDeg(double measured_deg, double model_deg) {
  return measured_deg - 360.0 * std::round((measured_deg - model_deg) / 360.0);
}

int Run(const IdentifyCliOptions& o) {
  const std::size_t min_samples = 10 * static_cast<std::size_t>(o.identify.structure.parameters());
  o.identify.structure.Validate();
  std::vector<IoRecord> records;
  for (const std::string& f : o.files)
    records.push_back(ReadRecord(f, o.input, o.output, min_samples));
  const IdentifyResult result = Identify(records, o.identify);
  const TransferFunction model = result.model.Normalized();
  double fit_sum = 0.0;
  for (double f : result.fit_percent) fit_sum += f;
  const double fit = fit_sum / static_cast<double>(result.fit_percent.size());
  std::optional<double> validation_fit;
  if (!o.validate.empty()) {
    const IoRecord v = ReadRecord(o.validate, o.input, o.output, min_samples);
    validation_fit = FitPercent(v.y, SimulateRecord(model, v));
  }
  // Bode comparison at the measured points.
  std::string csv =
      "frequency_rad_s,measured_magnitude_db,measured_phase_deg,model_magnitude_db,"
      "model_phase_deg,distortion_percent\n";
  for (const FrfPoint& p : result.frf) {
    const double model_phase = PhaseDeg(model, p.frequency_rad_s);
    csv +=
        fmt::format("{},{},{},{},{},{}\n", p.frequency_rad_s, 20 * std::log10(std::abs(p.response)),
                    NearestBranchDeg(std::arg(p.response) * 180 / M_PI, model_phase),
                    20 * std::log10(std::abs(model.FrequencyResponse(p.frequency_rad_s))),
                    model_phase, p.distortion_percent);
  }
  WriteFileAtomically(o.bode_file, csv);
  if (o.json) {
    Json j;
    j["numerator"] = model.num().coefficients();
    j["denominator"] = model.den().coefficients();
    Json poles = Json::array();
    for (const Complex& p : model.Poles()) poles.push_back({p.real(), p.imag()});
    j["poles"] = poles;
    j["fit_percent"] = fit;
    j["fit_percent_per_record"] = result.fit_percent;
    j["validation_fit_percent"] = validation_fit ? Json(*validation_fit) : Json(nullptr);
    j["frequency_domain_fit"] = {
        {"numerator", result.frequency_fit.Normalized().num().coefficients()},
        {"denominator", result.frequency_fit.Normalized().den().coefficients()}};
    j["output_error_iterations"] = result.output_error_iterations;
    std::puts(j.dump(2).c_str());
    return 0;
  }
  fmt::print("hydroservo identify: {} record(s), {} frequency point(s), {} zeros / {} poles{}\n",
             records.size(), result.frf.size(), o.identify.structure.num_order,
             o.identify.structure.den_order,
             o.identify.structure.integrator ? " (one at s = 0)" : "");
  fmt::print("  model      {}\n", model.ToString());
  fmt::print("  num        {}\n", fmt::join(model.num().coefficients(), " "));
  fmt::print("  den        {}\n", fmt::join(model.den().coefficients(), " "));
  fmt::print("  poles      {}\n", FormatRoots(model.Poles()));
  fmt::print("  fit        {:.2f} % on the estimation data (mean of {} record(s))\n", fit,
             result.fit_percent.size());
  if (validation_fit) fmt::print("  validation {:.2f} % on {}\n", *validation_fit, o.validate);
  double worst = 0.0;
  for (const FrfPoint& p : result.frf) worst = std::max(worst, p.distortion_percent);
  fmt::print("  distortion up to {:.3g} % of the output's fundamental (harmonics 2-5): {}\n", worst,
             worst < 1.0 ? "close to linear" : "visibly nonlinear");
  fmt::print("  wrote {} (measured points and model)\n", o.bode_file);
  return 0;
}

}  // namespace

void AddIdentifyCommand(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<IdentifyCliOptions>();
  CLI::App* cmd = app.add_subcommand(
      "identify", "fit a continuous transfer function to recorded input-output data");
  cmd->add_option("data", o->files, "CSV files with t_s and the input and output columns")
      ->required();
  cmd->add_option("--order", o->identify.structure.den_order,
                  "denominator order, the integrator included (eq. 11: 3 with --integrator)")
      ->required();
  cmd->add_option("--zeros", o->identify.structure.num_order, "numerator order")
      ->capture_default_str();
  cmd->add_flag("--integrator", o->identify.structure.integrator, "a known pole at s = 0");
  cmd->add_option("--input", o->input, "input column")->capture_default_str();
  cmd->add_option("--output", o->output, "output column")->capture_default_str();
  cmd->add_option("--validate", o->validate, "validation record: fit % of the model from rest");
  cmd->add_option("--skip-s", o->identify.skip_s,
                  "transient left out of the frequency estimates (s); default: a fifth, <= 2 s");
  cmd->add_option("--bode-file", o->bode_file, "where the Bode comparison goes")
      ->capture_default_str();
  cmd->add_flag("--json", o->json, "print JSON");
  cmd->callback([o, &exit_code] { exit_code = Run(*o); });
}

}  // namespace hydroservo::cli
