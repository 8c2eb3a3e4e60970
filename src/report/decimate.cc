#include "report/decimate.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_set>

namespace hydroservo {

int PixelColumns::Of(double x) const {
  const double lo = log_x ? std::log10(x_lo) : x_lo, hi = log_x ? std::log10(x_hi) : x_hi;
  const double at = log_x ? std::log10(x) : x;
  if (!(hi > lo)) return 0;
  const double c = std::floor((at - lo) / (hi - lo) * count);
  return static_cast<int>(std::clamp(c, 0.0, static_cast<double>(count - 1)));
}

std::vector<std::size_t> DecimatedIndices(std::span<const double> x, std::span<const double> y,
                                          const PixelColumns& columns) {
  const std::size_t n = x.size();
  const auto finite = [&](std::size_t i) {
    return std::isfinite(x[i]) && std::isfinite(y[i]) && (!columns.log_x || x[i] > 0.0);
  };
  std::vector<std::size_t> all(n);
  for (std::size_t i = 0; i < n; ++i) all[i] = i;
  double last_x = -INFINITY;
  for (std::size_t i = 0; i < n; ++i) {
    if (!finite(i)) continue;
    if (x[i] < last_x) return all;
    last_x = x[i];
  }
  if (n <= 4 * static_cast<std::size_t>(columns.count)) return all;

  std::vector<std::size_t> kept;
  bool in_gap = false;
  std::size_t i = 0;
  while (i < n) {
    if (!finite(i)) {
      if (!in_gap && !kept.empty()) kept.push_back(i);  // one gap marker per gap
      in_gap = true;
      ++i;
      continue;
    }
    in_gap = false;
    // One column of this stretch: from i to the last finite point in the same column.
    const int column = columns.Of(x[i]);
    std::size_t first = i, last = i, low = i, high = i;
    for (++i; i < n && finite(i) && columns.Of(x[i]) == column; ++i) {
      last = i;
      if (y[i] < y[low]) low = i;
      if (y[i] > y[high]) high = i;
    }
    std::size_t four[] = {first, low, high, last};
    std::sort(std::begin(four), std::end(four));
    for (std::size_t k = 0; k < 4; ++k)
      if (k == 0 || four[k] != four[k - 1]) kept.push_back(four[k]);
  }
  return kept;
}

std::vector<std::size_t> DistinctMarkerIndices(std::span<const double> x, std::span<const double> y,
                                               const PixelColumns& columns, double y_lo,
                                               double y_hi, int rows) {
  const PixelColumns vertical{y_lo, y_hi, rows, false};
  std::unordered_set<std::int64_t> taken;
  std::vector<std::size_t> kept;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i]) || (columns.log_x && !(x[i] > 0.0))) continue;
    const std::int64_t pixel =
        static_cast<std::int64_t>(columns.Of(x[i])) * rows + vertical.Of(y[i]);
    if (taken.insert(pixel).second) kept.push_back(i);
  }
  return kept;
}

}  // namespace hydroservo
