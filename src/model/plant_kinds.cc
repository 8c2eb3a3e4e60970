#include "model/plant_kinds.h"

#include <fmt/format.h>

#include "model/plant.h"

namespace hydroservo {

std::string_view PlantKindName(const PlantOptions& plant) {
  return VisitPlantKind(
      plant, [](auto kind, const auto&) -> std::string_view { return decltype(kind)::kName; });
}

std::string PlantKindList() {
  std::string out;
  ForEachPlantKind([&out](auto kind) {
    using K = decltype(kind);
    out += fmt::format("{}{} ({})", out.empty() ? "" : ", ", K::kName, K::kSummary);
  });
  return out;
}

std::string PlantKindsWithSets() {
  std::string out;
  ForEachPlantKind([&out](auto kind) {
    using K = decltype(kind);
    if (!K::SetNames().empty()) out += fmt::format("{}{}", out.empty() ? "" : ", ", K::kName);
  });
  return out;
}

std::vector<std::string> PlantKindNames() {
  std::vector<std::string> out;
  ForEachPlantKind([&out](auto kind) { out.emplace_back(decltype(kind)::kName); });
  return out;
}

std::unique_ptr<Plant> MakePlant(const PlantOptions& plant) {
  return VisitPlantKind(plant, [](auto kind, const auto& o) { return decltype(kind)::Make(o); });
}

PlantRanges RangesOf(const PlantOptions& plant) {
  return VisitPlantKind(plant, [](auto kind, const auto& o) {
    const auto& p = decltype(kind)::ParametersOf(o);
    return PlantRanges{p.half_stroke_m, p.supply_pressure_pa, p.max_command_v,
                       p.max_spool_position_m};
  });
}

}  // namespace hydroservo
