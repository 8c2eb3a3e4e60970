#include "io/plant_file.h"

#include <algorithm>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include <fmt/format.h>

#include "model/plant_kinds.h"

namespace hydroservo {
namespace {

// The catalog keys present onto c, each refused next to the model key it stands for or without
// the catalog key it qualifies; then the members they give, each checked against its rule at the
// catalog key.
template <PlantKindDescriptor K>
void ReadCatalogKeys(TomlTableReader& t, typename K::Parameters& p, CatalogInputs& c) {
  const std::vector<CatalogKey> keys = K::CatalogKeys();
  for (const CatalogKey& k : keys) {
    if (!t.Has(k.key)) {
      t.Accept(k.key);
      continue;
    }
    if (!k.needs.empty() && !t.Has(k.needs))
      t.Fail(k.key, fmt::format("qualifies {}: give it too (or remove {})", k.needs, k.key));
    if (t.Has(k.replaces))
      t.Fail(k.key, fmt::format("is {} in a catalog's form: give {} or {}, not both", k.replaces,
                                k.key, k.replaces));
    c.*k.member = t.Positive(k.key, 0.0);
  }
  K::ApplyCatalog(c, p);
  for (const CatalogKey& k : keys) {
    if (!(c.*k.member)) continue;
    for (const auto& info : K::Table())
      if (info.key == k.replaces && !info.Admits(p.*info.member))
        t.Fail(k.key, fmt::format("gives {} = {:g} {}, which violates the rule {} ({})", info.key,
                                  p.*info.member, info.unit, info.Rule(), info.description));
  }
}

// Reads every key of the kind's table present in the reader onto o, each checked against its own
// rule at once so that the message points at its line; then the catalog keys; then the rules
// between keys on the whole table, placed at the first key of the file the message names (a
// catalog key for the model key it gave).
template <PlantKindDescriptor K>
void ReadKeys(TomlTableReader& t, typename K::Options& o, CatalogInputs& catalog) {
  const auto table = K::Table();
  auto& p = K::ParametersOf(o);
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
  ReadCatalogKeys<K>(t, p, catalog);
  try {
    K::Validate(o);
  } catch (const std::invalid_argument& e) {
    // At the key the message names first ("parameter rod_side_area_m2 = ... <= cap_area_m2"):
    // the one it is about, when the file has it.
    const std::string message = e.what();
    std::size_t first = std::string::npos;
    std::string_view key;
    const auto consider = [&](std::string_view named, std::string_view in_file) {
      if (const std::size_t at = message.find(named); t.Has(in_file) && at < first)
        first = at, key = in_file;
    };
    for (const auto& info : table) consider(info.key, info.key);
    for (const CatalogKey& k : K::CatalogKeys()) consider(k.replaces, k.key);
    t.Fail(key.empty() ? std::string_view("kind") : key, message);
  }
}

// A key that belongs to another plant kind alone gets a message that says which.
template <PlantKindDescriptor K>
void RejectOtherKindsKeys(const TomlTableReader& t) {
  const auto own = K::Table();
  const auto ours = [&own](std::string_view key) {
    return std::any_of(own.begin(), own.end(), [&](const auto& i) { return i.key == key; });
  };
  ForEachPlantKind([&](auto other) {
    using O = decltype(other);
    if constexpr (!std::is_same_v<O, K>)
      for (const auto& info : O::Table())
        if (t.Has(info.key) && !ours(info.key))
          t.Fail(info.key, fmt::format("is a key of the {} plant; this [plant] is kind = \"{}\" "
                                       "(set kind = \"{}\" to use it)",
                                       O::kName, K::kName, O::kName));
  });
}

// The kind's options: its parameter set (or defaults) with the table's keys over it.
template <PlantKindDescriptor K>
typename K::Options ReadKind(TomlTableReader& t, CatalogInputs& catalog) {
  typename K::Options o;
  const std::vector<std::string> sets = K::SetNames();
  if (sets.empty()) {
    if (t.Has("parameter_set"))
      t.Fail("parameter_set", fmt::format("names a parameter set of the {} plant; the {} plant "
                                          "has none",
                                          PlantKindsWithSets(), K::kName));
    o = K::FromSet("");
  } else {
    const std::string set = t.String("parameter_set", sets.front());
    try {
      o = K::FromSet(set);
    } catch (const std::invalid_argument& e) {
      t.Fail("parameter_set", e.what());
    }
  }
  RejectOtherKindsKeys<K>(t);
  ReadKeys<K>(t, o, catalog);
  return o;
}

}  // namespace

PlantOptions ReadPlant(TomlTableReader& t, CatalogInputs& catalog) {
  const std::string kind =
      t.String("kind", std::string(std::tuple_element_t<0, PlantKinds>::kName));
  std::optional<PlantOptions> plant;
  ForEachPlantKind([&](auto k) {
    if (decltype(k)::kName == kind) plant = ReadKind<decltype(k)>(t, catalog);
  });
  if (!plant)
    t.Fail("kind", fmt::format("= \"{}\" is not allowed; allowed: {}", kind, PlantKindList()));
  try {
    t.RejectUnknownKeys();
  } catch (const UnknownKeyError& e) {
    // The list is the kind's own keys: say which kind, since another kind allows others.
    throw UnknownKeyError(fmt::format("{} (the keys of kind = \"{}\")", e.what(), kind));
  }
  return *plant;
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
