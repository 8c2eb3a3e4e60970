#pragma once
// The registry of plant kinds: a new kind is its descriptor (model/plant_kind.h) plus one entry
// in PlantKinds. PlantOptions, the reader, the writer, `params` and the factory follow from it.

#include <cstddef>
#include <memory>
#include <string>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <variant>
#include <vector>

#include "model/load_pressure_kind.h"
#include "model/plant.h"
#include "model/plant_kind.h"
#include "model/two_chamber_kind.h"

namespace hydroservo {

/// Every plant kind; the first is the default `[plant] kind`.
using PlantKinds = std::tuple<LoadPressureKind, TwoChamberKind>;

namespace plant_kinds_detail {
template <class Kinds>
struct Registry;
template <PlantKindDescriptor... K>
struct Registry<std::tuple<K...>> {
  using Options = std::variant<typename K::Options...>;
  template <class O>
  static constexpr std::size_t IndexOf() {
    constexpr bool is[] = {std::is_same_v<O, typename K::Options>...};
    for (std::size_t i = 0; i < sizeof...(K); ++i)
      if (is[i]) return i;
    return sizeof...(K);
  }
};
}  // namespace plant_kinds_detail

/// One alternative per plant kind, in PlantKinds' order.
using PlantOptions = plant_kinds_detail::Registry<PlantKinds>::Options;

/// The descriptor of the kind whose options are O.
template <class O>
using PlantKindOf = std::tuple_element_t<
    plant_kinds_detail::Registry<PlantKinds>::IndexOf<std::remove_cvref_t<O>>(), PlantKinds>;

/// Calls f(K{}) for each descriptor K, in PlantKinds' order.
template <class F>
void ForEachPlantKind(F&& f) {
  std::apply([&f](auto... kind) { (f(kind), ...); }, PlantKinds{});
}

/// f(K{}, options) with the descriptor of the kind `plant` holds; `plant` may be const or not.
template <class Options, class F>
requires std::is_same_v<std::remove_cvref_t<Options>, PlantOptions>
decltype(auto) VisitPlantKind(Options&& plant, F&& f) {
  return std::visit([&f](auto& o) -> decltype(auto) { return f(PlantKindOf<decltype(o)>{}, o); },
                    plant);
}

/// The `[plant] kind` of the options.
std::string_view PlantKindName(const PlantOptions& plant);

/// "load_pressure (the paper's symmetric plant), two_chamber (...)": the kinds allowed.
std::string PlantKindList();

/// "load_pressure": the kinds that have parameter sets, where a `parameter_set` belongs.
std::string PlantKindsWithSets();

/// Every kind's name, in PlantKinds' order.
std::vector<std::string> PlantKindNames();

/// The plant of the options' kind.
/// @throws std::invalid_argument when a parameter violates its rule.
std::unique_ptr<Plant> MakePlant(const PlantOptions& plant);

/// The ranges the plant MakePlant(plant) has (Plant::ranges()), read off the options without
/// building it: for the sensors, controllers and reports that need only the stroke, supply and
/// valve limits. Checks nothing: the options are a read or validated scenario's.
PlantRanges RangesOf(const PlantOptions& plant);

}  // namespace hydroservo
