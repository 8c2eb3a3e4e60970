// `hydroservo keys`: every scenario key that a kind's descriptor declares, as the manual's
// reference (docs/reference/keys.md is this output, and a test keeps it so): generated from the
// tables the reader checks against, so the manual cannot drift from the reader.

#include <cmath>
#include <cstdio>
#include <string>
#include <string_view>

#include <fmt/format.h>

#include "cli/commands.h"
#include "model/catalog_inputs.h"
#include "model/plant_kinds.h"
#include "model/supply_options.h"
#include "simulation/controller_descriptors.h"

namespace hydroservo::cli {
namespace {

// A table cell: Markdown would read a '|' as a column break.
std::string Cell(std::string_view text) {
  std::string out;
  for (char c : text) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out.empty() ? "-" : out;
}

std::string Value(double v) { return fmt::format("{}", v); }

// A kind's summary as a sentence.
std::string Sentence(std::string_view text) {
  std::string out(text);
  if (!out.empty() && out.front() >= 'a' && out.front() <= 'z') out.front() -= 'a' - 'A';
  return out + ".";
}

constexpr std::string_view kKeyHeader =
    "| key | unit | default | rule | description |\n|---|---|---|---|---|\n";

template <class Info, class Parameters>
std::string KeyRows(std::span<const Info> table, const Parameters& defaults,
                    std::string_view unset) {
  std::string out(kKeyHeader);
  for (const Info& info : table) {
    const double v = defaults.*info.member;
    out += fmt::format("| `{}` | {} | {} | {} | {} |\n", info.key, Cell(info.unit),
                       std::isnan(v) ? std::string(unset) : Value(v), Cell(info.Rule()),
                       Cell(info.description));
  }
  return out;
}

std::string CatalogRows(const std::vector<CatalogKey>& keys) {
  std::string out = "| key | unit | instead of | needs | description |\n|---|---|---|---|---|\n";
  for (const CatalogKey& k : keys)
    out += fmt::format("| `{}` | {} | `{}` | {} | {} |\n", k.key, Cell(k.unit), k.replaces,
                       k.needs.empty() ? "-" : fmt::format("`{}`", k.needs), Cell(k.description));
  return out;
}

std::string PlantSections() {
  std::string out;
  ForEachPlantKind([&out](auto kind) {
    using K = decltype(kind);
    const std::vector<std::string> sets = K::SetNames();
    const auto options = K::FromSet(sets.empty() ? "" : sets.front());
    out += fmt::format("\n## `[plant] kind = \"{}\"`\n\n{}", K::kName, Sentence(K::kSummary));
    if (!sets.empty()) out += fmt::format(" The defaults are the built-in set `{}`.", sets.front());
    out += "\n\n" + KeyRows(K::Table(), K::ParametersOf(options), "-");
    const std::vector<CatalogKey> catalog = K::CatalogKeys();
    if (!catalog.empty())
      out += "\nDatasheet keys, each instead of the model key it names (never both):\n\n" +
             CatalogRows(catalog);
  });
  return out;
}

std::string SupplySection() {
  return fmt::format(
      "\n## `[supply] kind = \"pump\"`\n\n`kind` is one of {}; \"constant\" (the default) takes "
      "no other key and holds the plant's `supply_pressure_pa`. A default of \"derived\" follows "
      "from the plant or another key: `relief_cracking_pressure_pa` the plant's "
      "`supply_pressure_pa`, `relief_override_pa` 10 % of the cracking pressure above tank, "
      "`relief_full_flow_m3_per_s` twice the pump's flow, `supply_bulk_modulus_pa` the plant's "
      "bulk modulus, `accumulator_precharge_pa` 70 % of the cracking pressure, "
      "`accumulator_dead_volume_m3` 0.5 % of the accumulator's volume.\n\n{}"
      "\n## `[supply] kind = \"pressure_compensated\"`\n\nEvery key of `kind = \"pump\"`, and "
      "the compensator's. Its derived defaults: `compensator_pressure_pa` the plant's "
      "`supply_pressure_pa`, `compensator_range_pa` 5 % of it above tank; the relief becomes a "
      "safety valve cracking at p_set + dp_c + 10 % of p_set above tank, and "
      "`accumulator_precharge_pa` is 70 % of p_set.\n\n{}",
      SupplyKindList(), KeyRows(SupplyParameterTable(), PumpSupplyParameters{}, "derived"),
      KeyRows(CompensatorParameterTable(), CompensatorParameters{}, "derived"));
}

std::string ControllerSections() {
  std::string out;
  for (const ControllerKindInfo& kind : ControllerKinds()) {
    out += fmt::format("\n## `[controller] kind = \"{}\"`\n\n{}\n\n", kind.name,
                       Sentence(kind.description));
    if (kind.keys.empty()) {
      out += "No other key.\n";
      continue;
    }
    out += kKeyHeader;
    for (const ControllerKeyDoc& k : kind.keys)
      out += fmt::format("| `{}` | {} | {} | {} | {} |\n", k.key, Cell(k.unit),
                         Cell(k.default_value), Cell(k.rule), Cell(k.description));
  }
  return out;
}

}  // namespace

void AddKeysCommand(CLI::App& app, int& exit_code) {
  CLI::App* cmd = app.add_subcommand(
      "keys", "print every [plant], [supply] and [controller] key of every kind (Markdown)");
  cmd->callback([&exit_code] {
    std::fputs(
        "# Scenario keys by kind\n\nGenerated by `hydroservo keys` from the tables the scenario "
        "reader checks against. Every key carries its unit in its name; a rule is what the "
        "reader accepts, and a value outside it is refused naming the file, line and key.\n",
        stdout);
    std::fputs(PlantSections().c_str(), stdout);
    std::fputs(SupplySection().c_str(), stdout);
    std::fputs(ControllerSections().c_str(), stdout);
    exit_code = 0;
  });
}

}  // namespace hydroservo::cli
