#include "model/plant_description.h"

#include <optional>
#include <stdexcept>

#include <fmt/format.h>

namespace hydroservo {

PlantDescription DescribePlant(const PlantOptions& plant, const ValveOperatingPoint& at) {
  return VisitPlantKind(plant, [&at](auto kind, const auto& o) {
    using K = decltype(kind);
    PlantDescription d{K::kName, {}, K::Derived(o, at)};
    for (const auto& info : K::Table())
      d.parameters.push_back(
          {info.key, K::ParametersOf(o).*info.member, info.unit, info.description, info.Rule()});
    return d;
  });
}

PlantOptions PlantFromSet(std::string_view kind, std::string_view set, std::string& source) {
  std::optional<PlantOptions> plant;
  ForEachPlantKind([&](auto k) {
    using K = decltype(k);
    if (K::kName != kind) return;
    const std::vector<std::string> sets = K::SetNames();
    if (sets.empty() && !set.empty())
      throw std::invalid_argument(
          fmt::format("parameter set \"{}\" names a set of the {} plant; the {} plant has none",
                      set, PlantKindsWithSets(), K::kName));
    const std::string name = set.empty() && !sets.empty() ? sets.front() : std::string(set);
    plant = K::FromSet(name);
    source = sets.empty() ? "defaults" : "set " + name;
  });
  if (!plant)
    throw std::invalid_argument(
        fmt::format("plant kind \"{}\" is not allowed; allowed: {}", kind, PlantKindList()));
  return *plant;
}

}  // namespace hydroservo
