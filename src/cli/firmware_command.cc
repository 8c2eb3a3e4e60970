// `hydroservo firmware SCENARIO --out DIR`: the header a user flashes with firmware/hs_pid.c, the
// scenario's gains in the firmware's formats with their quantization report.

#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "cli/commands.h"
#include "control/firmware_report.h"
#include "io/metrics_json.h"
#include "io/output_folder.h"
#include "io/run_manifest.h"
#include "io/scenario_file.h"
#include "io/toml_reader.h"
#include "model/plant_kinds.h"
#include "simulation/scenario_firmware.h"

namespace hydroservo::cli {
namespace {

struct FirmwareOptions {
  std::string scenario;
  std::string out = "hydroservo-firmware";
};

// A C double literal with the digits that round-trip ("5115.0", "0.001").
std::string CDouble(double v) {
  std::string text = fmt::format("{}", v);
  if (text.find_first_of(".e") == std::string::npos) text += ".0";
  return text;
}

// The header's text: the scaling the loop must keep, the report, the initializer.
std::string Header(const std::string& scenario, const MicrocontrollerLawOptions& law,
                   const Scenario& s, double half_stroke_m, const FirmwareGains& g) {
  const Potentiometer pot(s.sensor, half_stroke_m);
  const FirmwareScaling scaling = LoopScaling(law, pot);
  const int adc_max = (1 << s.sensor.adc_bits) - 1;
  const double counts_per_m = adc_max / (2.0 * half_stroke_m);
  const double counts_per_v = scaling.out_max / law.law.output_limit_v;
  std::string report = FirmwareReportTable(g, " *   ");
  std::string text = fmt::format(
      "/* hs_pid_config.h: written by `hydroservo firmware` from {} for firmware/hs_pid.c.\n"
      " *\n"
      " * Call hs_pid_step every HS_PID_SAMPLE_PERIOD_S = {} s with the reference and the\n"
      " * measured position in the potentiometer's ADC counts, {} bits over 0 .. {} V{}:\n"
      " *   counts = round((x + {} m) * {} counts/m), 0 at x = -{} m, {} at x = +{} m.\n"
      " * Apply its output {} sample(s) later (HS_PID_DELAY_SAMPLES) as a PWM duty of |u| counts,\n"
      " * its sign the direction: {} counts per volt, +-{} counts = +-{} V.\n"
      " *\n"
      " * The scenario's gains as the formats store them:\n",
      scenario.empty() ? "the built-in default scenario" : scenario, law.sample_period_s,
      s.sensor.adc_bits, s.sensor.supply_voltage_v,
      scaling.input_frac_bits == 0
          ? std::string()
          : fmt::format(" (input_frac_bits = {}: the gains are per {} counts)",
                        scaling.input_frac_bits, 1 << scaling.input_frac_bits),
      half_stroke_m, counts_per_m, half_stroke_m, adc_max, half_stroke_m, law.delay_samples,
      counts_per_v, scaling.out_max, law.law.output_limit_v);
  text += report;
  for (const std::string& w : FirmwareWarnings(g)) text += " * warning: " + w + "\n";
  const hs_pid_config& c = g.config;
  text += fmt::format(
      " */\n"
      "#ifndef HS_PID_CONFIG_H\n"
      "#define HS_PID_CONFIG_H\n\n"
      "#include \"hs_pid.h\"\n\n"
      "#define HS_PID_SAMPLE_PERIOD_S {}\n"
      "#define HS_PID_DELAY_SAMPLES {}\n"
      "#define HS_PID_ADC_COUNTS_PER_M {}\n"
      "#define HS_PID_PWM_COUNTS_PER_V {}\n\n"
      "/* const hs_pid_config config = HS_PID_CONFIG;\n"
      " * fields: kp_q8, ki_q18, kd_q4, a_q12, out_max, input_frac_bits */\n"
      "#define HS_PID_CONFIG {{{}, {}, {}, {}, {}, {}}}\n\n"
      "#endif\n",
      CDouble(law.sample_period_s), law.delay_samples, CDouble(counts_per_m), CDouble(counts_per_v),
      c.kp_q8, c.ki_q18, c.kd_q4, c.a_q12, c.out_max, c.input_frac_bits);
  return text;
}

// The [controller] table of the scenario file, to place a message at a key's line; nullopt for
// the built-in scenario or a file without the table.
struct ControllerTable {
  toml::table document;
  const toml::table* controller = nullptr;
};

ControllerTable ReadControllerTable(const std::string& scenario) {
  ControllerTable t;
  if (scenario.empty()) return t;
  t.document = ParseToml(ReadScenarioText(scenario), scenario);
  t.controller = t.document["controller"].as_table();
  return t;
}

// "FILE:LINE:COLUMN: [controller] KEY ...": at the key's line, or at the table's when the file
// leaves the key to the reader's default or design; without a table, at the file.
[[noreturn]] void Refuse(const std::string& scenario, const ControllerTable& t,
                         const std::string& key, const std::string& message) {
  if (t.controller == nullptr)
    throw std::invalid_argument(
        fmt::format("firmware: {}: [controller] {}",
                    scenario.empty() ? "the built-in default scenario" : scenario, message));
  TomlTableReader(*t.controller, scenario, "controller").Fail(key, message);
}

int Run(const FirmwareOptions& o) {
  const Scenario s = o.scenario.empty() ? DefaultScenario() : LoadScenario(o.scenario);
  const std::string where = o.scenario.empty() ? "the default scenario" : o.scenario;
  std::optional<MicrocontrollerLawOptions> law = FirmwareLaw(s.controller);
  if (!law)
    throw std::invalid_argument(fmt::format(
        "firmware: {}: [controller] kind = \"{}\": the firmware runs pd_microcontroller or "
        "pid_microcontroller (it is a PID)",
        where, ControllerKind(s.controller)));
  // What the firmware can run, as firmware = true requires it; the reader has checked all of it
  // at its lines when the file says firmware = true, here the file may not.
  law->firmware = true;
  const ControllerTable table = ReadControllerTable(o.scenario);
  const auto in_file = [&](const std::string& key) {
    return table.controller != nullptr && table.controller->contains(key);
  };
  if (const std::optional<FirmwareObstacle> obstacle = FindFirmwareObstacle(*law))
    Refuse(o.scenario, table, obstacle->key, obstacle->Message(!in_file(obstacle->key)));
  const double half_stroke_m = RangesOf(s.plant).half_stroke_m;
  FirmwareGains g;
  try {
    law->Validate();
    g = OnlyKindKeys(s.controller, FirmwareGainsFor(*law, s.sensor, half_stroke_m));
  } catch (const FirmwareGainError& e) {
    Refuse(o.scenario, table, e.key(),
           in_file(e.key()) ? e.what() : std::string(e.what()) + " (the reader's default)");
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(fmt::format("firmware: {}: [controller] {}", where, e.what()));
  }
  const std::string header = Header(o.scenario, *law, s, half_stroke_m, g);
  const OutputFolder folder(o.out, "firmware");
  const std::filesystem::path& dir = folder.dir();
  RunFiles files(dir);
  files.Add("hs_pid_config.h").Write(header);
  files.Commit({{"command", "firmware"}, {"scenario", o.scenario}});
  for (const std::string& w : FirmwareWarnings(g))
    std::fprintf(stderr, "hydroservo: warning: firmware: %s\n", w.c_str());
  fmt::print("hydroservo firmware: {}\n{}\n  wrote {}\n",
             o.scenario.empty() ? "the built-in default scenario" : o.scenario,
             FirmwareReportTable(g, "  "), (dir / "hs_pid_config.h").string());
  return 0;
}

}  // namespace

void AddFirmwareCommand(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<FirmwareOptions>();
  CLI::App* cmd = app.add_subcommand(
      "firmware",
      "write the C header (hs_pid_config.h) with the scenario's PD/PID gains for "
      "firmware/hs_pid.c");
  cmd->add_option("scenario", o->scenario, "scenario file (TOML); none: the built-in default");
  cmd->add_option("--out", o->out, "output folder for hs_pid_config.h")->capture_default_str();
  cmd->callback([o, &exit_code] { exit_code = Run(*o); });
}

}  // namespace hydroservo::cli
