#include "io/plant_file.h"

#include <algorithm>
#include <stdexcept>

#include <fmt/format.h>

#include "model/two_chamber_parameters.h"

namespace hydroservo {
namespace {

// Reads every key of `table` present in the reader onto p. Each value is checked on its own at
// once, against `base` with only that key changed, so that the message points at its line.
template <class P, class Check>
void ReadKeys(TomlTableReader& t, std::span<const BasicParameterInfo<P>> table, const P& base,
              Check check, P& p) {
  for (const auto& info : table) {
    if (!t.Has(info.key)) {
      t.Accept(info.key);
      continue;
    }
    p.*info.member = t.Number(info.key, p.*info.member);
    try {
      P single = base;
      single.*info.member = p.*info.member;
      check(single);
    } catch (const std::invalid_argument& e) {
      t.Fail(info.key, e.what());
    }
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
  const PlantParameters base = p;
  ReadKeys(
      t, ParameterTable(), base, [](const PlantParameters& q) { Validate(q); }, p);
  return p;
}

TwoChamberOptions ReadTwoChamber(TomlTableReader& t) {
  if (t.Has("parameter_set"))
    t.Fail("parameter_set", "names a set of the paper's plant; the two_chamber plant has none");
  RejectOtherKindsKeys(t, TwoChamberParameterTable(), ParameterTable(), "two_chamber",
                       "load_pressure");
  TwoChamberOptions o;
  const TwoChamberParameters base = o.parameters;
  ReadKeys(
      t, TwoChamberParameterTable(), base, [](const TwoChamberParameters& q) { Validate(q); },
      o.parameters);
  // The rules between keys (the rod side's area below the cap's, ...) on the whole table.
  try {
    Validate(o.parameters);
  } catch (const std::invalid_argument& e) {
    t.Fail("kind", e.what());
  }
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
