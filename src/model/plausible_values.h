#pragma once
// Values no real servo press has: each is most likely a unit slip (mm^2 typed as m^2, bar as Pa),
// and a run on it is long and its numbers meaningless. They stay runnable for those who mean
// them; the tool warns, naming the key, before the run.

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "model/parameters.h"

namespace hydroservo {

/// "[plant] KEY = VALUE UNIT is above HIGH UNIT, beyond any real servo press: SLIP?" when the
/// key has a plausible range and the value lies outside it; nullopt otherwise.
std::optional<std::string> ImplausibleValue(std::string_view key, double value,
                                            std::string_view unit);

/// ImplausibleValue for each parameter of a plant's table, in the table's order.
template <class P>
std::vector<std::string> ImplausibleValues(std::span<const BasicParameterInfo<P>> table,
                                           const P& p) {
  std::vector<std::string> out;
  for (const auto& info : table)
    if (auto w = ImplausibleValue(info.key, p.*info.member, info.unit)) out.push_back(*w);
  return out;
}

}  // namespace hydroservo
