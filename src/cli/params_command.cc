#include <algorithm>
#include <cstdio>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "io/scenario_file.h"
#include "model/plant_description.h"
#include "model/supplied_plant.h"
#include "model/supply_unit.h"

namespace hydroservo::cli {
namespace {

struct ParamsOptions {
  std::string set;
  std::string kind{std::tuple_element_t<0, PlantKinds>::kName};
  std::string file;
  bool json = false;
  double spool_position_m = 0.0;
  double load_pressure_pa = 0.0;
};

// Each derived row as "KEY VALUE UNIT NOTE", the key and unit columns as wide as the longest of
// every section needs, so that the sections line up.
void PrintText(const std::string& source, const PlantDescription& d) {
  fmt::print("parameters ({}, {} plant)\n", source, d.kind);
  for (const ParameterRow& r : d.parameters)
    fmt::print("  {:<32} {:>12.6g} {:<11} {} [{}]\n", r.key, r.value, r.unit, r.description,
               r.rule);
  std::size_t key_width = 0, unit_width = 0;
  for (const DerivedSection& section : d.derived)
    for (const DerivedRow& r : section.rows) {
      key_width = std::max(key_width, r.key.size() + 2);
      unit_width = std::max(unit_width, r.unit.size() + 1);
    }
  for (const DerivedSection& section : d.derived) {
    fmt::print("\n{}\n", section.title);
    for (const DerivedRow& r : section.rows)
      fmt::print("  {:<{}} {:>12.6g} {:<{}} {}\n", r.key, key_width, r.value, r.unit, unit_width,
                 r.note);
  }
}

void PrintJson(const std::string& source, const PlantDescription& d) {
  nlohmann::ordered_json j;
  j["source"] = source;
  j["kind"] = d.kind;
  for (const ParameterRow& r : d.parameters) {
    j["parameters"][std::string(r.key)] = r.value;
    j["units"][std::string(r.key)] = r.unit;
  }
  for (const DerivedSection& section : d.derived) {
    for (const DerivedRow& r : section.inputs) j["derived"][r.key] = r.value;
    for (const DerivedRow& r : section.rows) j["derived"][r.key] = r.value;
  }
  std::puts(j.dump(2).c_str());
}

// True when a section of d is computed at the operating point (its inputs).
bool TakesOperatingPoint(const PlantDescription& d) {
  return std::any_of(d.derived.begin(), d.derived.end(),
                     [](const DerivedSection& s) { return !s.inputs.empty(); });
}

int Run(const ParamsOptions& o, bool set_given, bool kind_given, bool point_given) {
  // A file names its own plant.
  if (!o.file.empty() && (set_given || kind_given))
    throw std::invalid_argument(
        "--file takes the plant of the scenario file: give no --set or --kind");
  std::string source = o.file;
  Scenario scenario;
  if (o.file.empty()) {
    scenario.plant = PlantFromSet(o.kind, set_given ? o.set : "", source);
  } else {
    scenario = LoadScenario(o.file);
  }
  const PlantOptions& plant = scenario.plant;
  PlantDescription d = DescribePlant(plant, {o.spool_position_m, o.load_pressure_pa});
  if (scenario.supply.kind != SupplyKind::kConstant)
    d.derived.push_back(DescribeSupply(scenario.supply, SupplyContextOf(plant)));
  if (point_given && !TakesOperatingPoint(d))
    throw std::invalid_argument(fmt::format(
        "--spool-position-m and --load-pressure-pa choose where the load-pressure plant's valve "
        "coefficients are linearized; the {} plant prints none (`analyze --linearize FILE "
        "--position-m X --velocity-m-s V` linearizes it at a steady motion)",
        d.kind));
  if (o.json) {
    PrintJson(source, d);
  } else {
    PrintText(source, d);
  }
  return 0;
}

// "load_pressure (with --set) or two_chamber": the kinds --kind takes.
std::string KindHelp() {
  const std::vector<std::string> names = PlantKindNames();
  std::string out;
  ForEachPlantKind([&](auto kind) {
    using K = decltype(kind);
    const std::string_view sep = out.empty() ? "" : K::kName == names.back() ? " or " : ", ";
    out += fmt::format("{}{}{}", sep, K::kName, K::SetNames().empty() ? "" : " (with --set)");
  });
  return out;
}

}  // namespace

void AddParamsCommand(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<ParamsOptions>();
  CLI::App* cmd = app.add_subcommand("params", "print the plant parameters and derived quantities");
  cmd->add_option("--set", o->set, "built-in parameter set: paper-5.2 (default) or paper-table1");
  cmd->add_option("--file", o->file, "take the [plant] of this scenario file instead (any kind)");
  cmd->add_option("--kind", o->kind, "the defaults of this plant kind: " + KindHelp())
      ->check(CLI::IsMember(PlantKindNames()));
  cmd->add_option("--spool-position-m", o->spool_position_m,
                  "operating point of the valve coefficients: spool position (m)");
  cmd->add_option("--load-pressure-pa", o->load_pressure_pa,
                  "operating point of the valve coefficients: load pressure (Pa)");
  cmd->add_flag("--json", o->json,
                "print JSON: {\"source\", \"kind\", \"parameters\", \"units\", \"derived\"}");
  cmd->callback([o, cmd, &exit_code] {
    exit_code = Run(*o, cmd->count("--set") > 0, cmd->count("--kind") > 0,
                    cmd->count("--spool-position-m") + cmd->count("--load-pressure-pa") > 0);
  });
}

}  // namespace hydroservo::cli
