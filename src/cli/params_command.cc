#include <cstdio>
#include <memory>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "io/scenario_file.h"
#include "model/derived.h"
#include "model/parameters.h"
#include "model/two_chamber_derived.h"

namespace hydroservo::cli {
namespace {

struct ParamsOptions {
  std::string set = "paper-5.2";
  std::string kind = "load_pressure";
  std::string file;
  bool json = false;
  double spool_position_m = 0.0;
  double load_pressure_pa = 0.0;
};

// Whether p is one of the paper's parameter sets, every value as the set has it.
bool IsParameterSet(const PlantParameters& p) {
  for (const std::string& name : ParameterSetNames()) {
    const PlantParameters set = ParameterSet(name);
    bool same = true;
    for (const ParameterInfo& info : ParameterTable())
      same = same && p.*info.member == set.*info.member;
    if (same) return true;
  }
  return false;
}

void PrintText(const std::string& source, const PlantParameters& p, const DerivedQuantities& d,
               const BlockedPiston& b, const ValveCoefficients& v, const ParamsOptions& o) {
  fmt::print("parameters ({})\n", source);
  for (const ParameterInfo& info : ParameterTable())
    fmt::print("  {:<32} {:>12.6g} {:<11} {} [{}]\n", info.key, p.*info.member, info.unit,
               info.description, info.Rule());
  fmt::print("\nderived quantities\n");
  const auto row = [](const char* key, double value, const char* unit, const std::string& note) {
    fmt::print("  {:<38} {:>12.6g} {:<20} {}\n", key, value, unit, note);
  };
  // What the paper printed for its own press only: a user's plant is not the paper's.
  const bool papers = IsParameterSet(p);
  const auto paper_note = [papers](std::string formula, const char* note) {
    return papers ? formula + "; " + note : formula;
  };
  row("c0", d.c0, "m^2/sqrt(kg/m^3)",
      paper_note("C_d w / sqrt(rho)", "paper 5.2 prints 4.9427e-5"));
  row("gamma", d.gamma, "(Pa/s)/(m sqrt(Pa))",
      paper_note("4 beta_e C_0 / V_t", "paper prints 2.917e9"));
  row("alpha", d.alpha, "Pa/m", paper_note("4 beta_e A / V_t", "paper prints 7.2e9, a misprint"));
  row("beta", d.beta, "1/s",
      paper_note("4 beta_e C_tm / V_t", "paper's \"beta = 29.5\" is sqrt(rho), not this"));
  row("max_flow_m3_s", d.max_flow_m3_s, "m^3/s",
      paper_note("C_0 x_v,max sqrt(P_s)", "paper's valve limit 2.5e-5"));
  row("no_load_speed_m_s", d.no_load_speed_m_s, "m/s", "max_flow / A");
  row("hydraulic_natural_frequency_rad_s", d.hydraulic_natural_frequency_rad_s, "rad/s",
      "sqrt(4 beta_e A^2 / (V_t m))");
  row("stall_force_n", d.stall_force_n, "N", "P_s A, reached only without leakage");
  row("blocked_piston_load_pressure_pa", b.load_pressure_pa, "Pa",
      "valve open, piston blocked: C_tm P_L = Q_L(x_v,max, P_L)");
  row("blocked_piston_force_n", b.force_n, "N", "A P_L there: the force the plant can reach");
  fmt::print("\nvalve coefficients at x_v = {:g} m, P_L = {:g} Pa (eq. 4 linearized)\n",
             o.spool_position_m, o.load_pressure_pa);
  row("flow_gain_m2_s", v.flow_gain_m2_s, "m^2/s", "K_q = dQ_L/dx_v");
  row("flow_pressure_coefficient_m3_per_s_pa", v.flow_pressure_m3_per_s_pa, "m^3/(s Pa)",
      "K_c = -dQ_L/dP_L");
}

// The two-chamber plant's parameters and what follows from them (DESIGN.md 2b).
int RunTwoChamber(const std::string& source, const TwoChamberParameters& p, bool json) {
  Validate(p);
  const TwoChamberDerived d = DeriveTwoChamber(p);
  const BlockedChambers extend = SolveBlockedChambers(p, p.max_spool_position_m);
  const BlockedChambers retract = SolveBlockedChambers(p, -p.max_spool_position_m);
  const double null_flow = NullLeakageFlow(p);
  struct Row {
    const char* key;
    double value;
    const char* unit;
    const char* note;
  };
  const Row rows[] = {
      {"hydraulic_natural_frequency_mid_stroke_rad_s", d.mid_stroke_frequency_rad_s, "rad/s",
       "sqrt((beta_e/m)(A1^2/V1 + A2^2/V2)) at x = 0"},
      {"hydraulic_natural_frequency_min_rad_s", d.min_frequency_rad_s, "rad/s",
       "its minimum over the stroke"},
      {"hydraulic_natural_frequency_min_at_m", d.min_frequency_position_m, "m", "where it is"},
      {"extend_speed_m_s", d.extend_speed_m_s, "m/s",
       "no load, spool at its stop (regularization, leakage, friction neglected)"},
      {"retract_speed_m_s", d.retract_speed_m_s, "m/s", "the same, retracting"},
      {"extend_stall_force_n", d.extend_stall_force_n, "N", "A1 P_s - A2 P_t, without leakage"},
      {"retract_stall_force_n", d.retract_stall_force_n, "N", "A2 P_s - A1 P_t, without leakage"},
      {"blocked_extend_cap_pressure_pa", extend.cap_pressure_pa, "Pa",
       "piston blocked, spool at +x_v,max: what the leakage lets the cap chamber reach"},
      {"blocked_extend_rod_pressure_pa", extend.rod_pressure_pa, "Pa", "and the rod chamber"},
      {"blocked_extend_force_n", extend.piston_force_n, "N", "A1 P1 - A2 P2 there"},
      {"blocked_retract_force_n", retract.piston_force_n, "N",
       "the same with the spool at -x_v,max (negative: pulling)"},
      {"null_leakage_m3_s", null_flow, "m^3/s",
       "supply flow of the centred spool against a blocked piston"},
  };
  if (json) {
    nlohmann::ordered_json j;
    j["source"] = source;
    j["kind"] = "two_chamber";
    for (const TwoChamberParameterInfo& info : TwoChamberParameterTable()) {
      j["parameters"][std::string(info.key)] = p.*info.member;
      j["units"][std::string(info.key)] = info.unit;
    }
    for (const Row& r : rows) j["derived"][r.key] = r.value;
    std::puts(j.dump(2).c_str());
    return 0;
  }
  fmt::print("parameters ({}, two_chamber plant)\n", source);
  for (const TwoChamberParameterInfo& info : TwoChamberParameterTable())
    fmt::print("  {:<32} {:>12.6g} {:<11} {} [{}]\n", info.key, p.*info.member, info.unit,
               info.description, info.Rule());
  fmt::print("\nderived quantities\n");
  for (const Row& r : rows)
    fmt::print("  {:<46} {:>12.6g} {:<6} {}\n", r.key, r.value, r.unit, r.note);
  return 0;
}

int Run(const ParamsOptions& o, bool set_given, bool kind_given) {
  // A file names its own plant; the two-chamber plant has no parameter sets.
  if (!o.file.empty() && (set_given || kind_given))
    throw std::invalid_argument(
        "--file takes the plant of the scenario file: give no --set or --kind");
  if (o.kind == "two_chamber" && set_given)
    throw std::invalid_argument(
        "--set names a parameter set of the paper's plant; the two_chamber plant has none");
  PlantParameters p;
  std::string source;
  if (!o.file.empty()) {
    const Scenario s = LoadScenario(o.file);
    if (const auto* two_chamber = std::get_if<TwoChamberOptions>(&s.plant))
      return RunTwoChamber(o.file, two_chamber->parameters, o.json);
    p = s.RequirePaperPlant("params");
    source = o.file;
  } else if (o.kind == "two_chamber") {
    return RunTwoChamber("defaults", TwoChamberParameters{}, o.json);
  } else {
    p = ParameterSet(o.set);
    source = "set " + o.set;
  }
  Validate(p);
  const DerivedQuantities d = Derive(p);
  const BlockedPiston b = SolveBlockedPiston(p);
  const ValveCoefficients v = LinearizeValve(p, o.spool_position_m, o.load_pressure_pa);
  if (!o.json) {
    PrintText(source, p, d, b, v, o);
    return 0;
  }
  nlohmann::ordered_json j;
  j["source"] = source;
  for (const ParameterInfo& info : ParameterTable()) {
    j["parameters"][std::string(info.key)] = p.*info.member;
    j["units"][std::string(info.key)] = info.unit;
  }
  j["derived"] = {{"c0", d.c0},
                  {"gamma", d.gamma},
                  {"alpha", d.alpha},
                  {"beta", d.beta},
                  {"max_flow_m3_s", d.max_flow_m3_s},
                  {"no_load_speed_m_s", d.no_load_speed_m_s},
                  {"hydraulic_natural_frequency_rad_s", d.hydraulic_natural_frequency_rad_s},
                  {"stall_force_n", d.stall_force_n},
                  {"blocked_piston_load_pressure_pa", b.load_pressure_pa},
                  {"blocked_piston_force_n", b.force_n},
                  {"spool_position_m", o.spool_position_m},
                  {"load_pressure_pa", o.load_pressure_pa},
                  {"flow_gain_m2_s", v.flow_gain_m2_s},
                  {"flow_pressure_coefficient_m3_per_s_pa", v.flow_pressure_m3_per_s_pa}};
  std::puts(j.dump(2).c_str());
  return 0;
}

}  // namespace

void AddParamsCommand(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<ParamsOptions>();
  CLI::App* cmd = app.add_subcommand("params", "print the plant parameters and derived quantities");
  cmd->add_option("--set", o->set, "built-in parameter set: paper-5.2 (default) or paper-table1");
  cmd->add_option("--file", o->file,
                  "take the [plant] of this scenario file instead (either kind)");
  cmd->add_option("--kind", o->kind,
                  "the defaults of this plant kind: load_pressure (with --set) or two_chamber")
      ->check(CLI::IsMember({"load_pressure", "two_chamber"}));
  cmd->add_option("--spool-position-m", o->spool_position_m,
                  "operating point of the valve coefficients: spool position (m)");
  cmd->add_option("--load-pressure-pa", o->load_pressure_pa,
                  "operating point of the valve coefficients: load pressure (Pa)");
  cmd->add_flag("--json", o->json, "print JSON: {\"parameters\", \"units\", \"derived\"}");
  cmd->callback([o, cmd, &exit_code] {
    exit_code = Run(*o, cmd->count("--set") > 0, cmd->count("--kind") > 0);
  });
}

}  // namespace hydroservo::cli
