#include "io/plant_file.h"

#include <algorithm>
#include <stdexcept>

#include <fmt/format.h>

#include "model/two_chamber_parameters.h"

namespace hydroservo {
namespace {

// Reads every key of `table` present in the reader onto p, each checked against its own rule at
// once so that the message points at its line; then the rules between keys on the whole table,
// placed at the first key of the file the message names.
template <class P>
void ReadKeys(TomlTableReader& t, std::span<const BasicParameterInfo<P>> table, P& p) {
  for (const auto& info : table) {
    if (!t.Has(info.key)) {
      t.Accept(info.key);
      continue;
    }
    p.*info.member = t.Number(info.key, p.*info.member);
    try {
      CheckParameterRules(std::span(&info, 1), p, "");
    } catch (const std::invalid_argument& e) {
      t.Fail(info.key, e.what());
    }
  }
  try {
    Validate(p);
  } catch (const std::invalid_argument& e) {
    // At the key the message names first ("parameter rod_side_area_m2 = ... <= cap_area_m2"):
    // the one it is about, when the file has it.
    const std::string message = e.what();
    std::size_t first = std::string::npos;
    std::string_view key;
    for (const auto& info : table)
      if (const std::size_t at = message.find(info.key); t.Has(info.key) && at < first)
        first = at, key = info.key;
    t.Fail(key.empty() ? std::string_view("kind") : key, message);
  }
}

// A key that belongs to the other plant kind alone gets a message that says so.
template <class P, class Q>
void RejectOtherKindsKeys(const TomlTableReader& t, std::span<const BasicParameterInfo<P>> own,
                          std::span<const BasicParameterInfo<Q>> other, std::string_view kind,
                          std::string_view other_kind) {
  const auto ours = [&](std::string_view key) {
    return std::any_of(own.begin(), own.end(), [&](const auto& i) { return i.key == key; });
  };
  for (const auto& info : other)
    if (t.Has(info.key) && !ours(info.key))
      t.Fail(info.key, fmt::format("is a key of the {} plant; this [plant] is kind = \"{}\" "
                                   "(set kind = \"{}\" to use it)",
                                   other_kind, kind, other_kind));
}

PlantParameters ReadLoadPressure(TomlTableReader& t) {
  const std::string set = t.String("parameter_set", ParameterSetNames().front());
  PlantParameters p;
  try {
    p = ParameterSet(set);
  } catch (const std::invalid_argument& e) {
    t.Fail("parameter_set", e.what());
  }
  RejectOtherKindsKeys(t, ParameterTable(), TwoChamberParameterTable(), "load_pressure",
                       "two_chamber");
  ReadKeys(t, ParameterTable(), p);
  return p;
}

TwoChamberOptions ReadTwoChamber(TomlTableReader& t) {
  if (t.Has("parameter_set"))
    t.Fail("parameter_set", "names a set of the paper's plant; the two_chamber plant has none");
  RejectOtherKindsKeys(t, TwoChamberParameterTable(), ParameterTable(), "two_chamber",
                       "load_pressure");
  TwoChamberOptions o;
  ReadKeys(t, TwoChamberParameterTable(), o.parameters);
  return o;
}

}  // namespace

PlantOptions ReadPlant(TomlTableReader& t) {
  const std::string kind = t.String("kind", "load_pressure");
  PlantOptions plant;
  if (kind == "load_pressure") {
    plant = ReadLoadPressure(t);
  } else if (kind == "two_chamber") {
    plant = ReadTwoChamber(t);
  } else {
    t.Fail("kind", fmt::format("= \"{}\" is not allowed; allowed: load_pressure (the paper's "
                               "symmetric plant), two_chamber (a single- or double-rod cylinder)",
                               kind));
  }
  t.RejectUnknownKeys();
  return plant;
}

ExternalForce ReadExternalForce(TomlTableReader& t, double half_stroke_m) {
  ExternalForce f;
  const std::string kind = t.String("kind", "none");
  if (kind == "none") {
    f.kind = ExternalForceKind::kNone;
  } else if (kind == "constant") {
    f.kind = ExternalForceKind::kConstant;
    f.force_n = t.Number(kExternalForceKey, f.force_n);
  } else if (kind == "table") {
    f.kind = ExternalForceKind::kTable;
    f.times_s = t.Numbers(kExternalTimesKey, {});
    f.forces_n = t.Numbers(kExternalForcesKey, {});
  } else if (kind == "workpiece") {
    f.kind = ExternalForceKind::kWorkpiece;
    f.workpiece_position_m = t.Number(kWorkpiecePositionKey, f.workpiece_position_m);
    f.workpiece_stiffness_n_per_m = t.Number(kWorkpieceStiffnessKey, f.workpiece_stiffness_n_per_m);
    f.workpiece_damping_n_s_per_m2 = t.Number(kWorkpieceDampingKey, f.workpiece_damping_n_s_per_m2);
  } else {
    t.Fail("kind",
           fmt::format("= \"{}\" is not allowed; allowed: none, constant, table, workpiece", kind));
  }
  t.RejectUnknownKeys();
  try {
    Validate(f, half_stroke_m);
  } catch (const std::invalid_argument& e) {
    // Point at the key the message is about, when the file has it.
    const std::string message = e.what();
    for (const char* key : {kExternalForceKey, kExternalTimesKey, kExternalForcesKey,
                            kWorkpiecePositionKey, kWorkpieceStiffnessKey, kWorkpieceDampingKey})
      if (t.Has(key) && message.find(key) != std::string::npos) t.Fail(key, message);
    t.Fail("kind", message);
  }
  return f;
}

}  // namespace hydroservo
