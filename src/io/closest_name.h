#pragma once
// The allowed name nearest a misspelt one, for "did you mean" in the readers' messages.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace hydroservo {

/// The name of `allowed` nearest `given` by edit distance (insertions, deletions, substitutions
/// and swaps of neighbours cost 1), when it is near enough to be a slip: at most 2 edits, and
/// fewer than a third of the given name's length; or the name the given one is with a unit suffix
/// ("final" for "final_m"). nullopt otherwise.
std::optional<std::string> ClosestName(std::string_view given,
                                       const std::vector<std::string>& allowed);

}  // namespace hydroservo
