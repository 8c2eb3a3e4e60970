#pragma once
// A plant's parameters and derived quantities as rows of data: what `hydroservo params` and
// Python's hydroservo.params render, each in its own form, from the kind's descriptor.

#include <string>
#include <string_view>
#include <vector>

#include "model/plant_kinds.h"

namespace hydroservo {

/// One parameter as the plant has it, with its table entry.
struct ParameterRow {
  std::string_view key;
  double value;
  std::string_view unit;
  std::string_view description;
  std::string rule;  ///< "> 0", "in (0, 1]", ...
};

struct PlantDescription {
  std::string_view kind;  ///< `[plant] kind`
  std::vector<ParameterRow> parameters;
  std::vector<DerivedSection> derived;
};

/// The rows of `plant`'s kind, its derived quantities at `at` (where the kind uses it).
/// @throws std::invalid_argument when a parameter violates its rule or `at` lies outside the
///         valve's range.
PlantDescription DescribePlant(const PlantOptions& plant, const ValveOperatingPoint& at = {});

/// The options of kind `kind`: parameter set `set` when it has sets (empty: its first), else its
/// defaults; `source` is set to "set NAME" or "defaults".
/// @throws std::invalid_argument naming the allowed kinds, or the allowed sets, or that the kind
///         has none when `set` is given for a kind without sets.
PlantOptions PlantFromSet(std::string_view kind, std::string_view set, std::string& source);

}  // namespace hydroservo
