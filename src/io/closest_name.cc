#include "io/closest_name.h"

#include <algorithm>

namespace hydroservo {
namespace {

// Optimal string alignment distance (Damerau-Levenshtein without re-edits of a swapped pair).
std::size_t EditDistance(std::string_view a, std::string_view b) {
  std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
  for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i)
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[a.size()][b.size()];
}

}  // namespace

std::optional<std::string> ClosestName(std::string_view given,
                                       const std::vector<std::string>& allowed) {
  // A name far longer than any key is no slip, and its table would be large.
  constexpr std::size_t kLongestCompared = 200;
  if (given.size() > kLongestCompared) return std::nullopt;
  // A name without its unit suffix ("final" for "final_m"): the unit is the slip, not a letter.
  for (const std::string& name : allowed)
    if (name.size() > given.size() + 1 && name.starts_with(given) && name[given.size()] == '_' &&
        name.find('_', given.size() + 1) == std::string::npos)
      return name;
  std::optional<std::string> best;
  std::size_t best_distance = 3;  // at most 2 edits
  for (const std::string& name : allowed) {
    const std::size_t d = EditDistance(given, name);
    if (d < best_distance && 3 * d < given.size()) {
      best = name;
      best_distance = d;
    }
  }
  return best;
}

}  // namespace hydroservo
