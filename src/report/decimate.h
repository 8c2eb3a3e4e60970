#pragma once
// A line plot of a million points looks exactly like one of a few thousand when each pixel column
// keeps the points that decide what it shows: its first and last point (where the line enters and
// leaves the column) and its lowest and highest (how far it reaches). This is M4 aggregation
// (Jugel et al., "M4: a visualization-oriented time series data aggregation", VLDB 2014), which
// draws the same pixels as the full series for a line of any width.

#include <cstddef>
#include <span>
#include <vector>

namespace hydroservo {

/// The pixel columns a series is cut into: equal slices of [x_lo, x_hi], of log10 x when `log_x`.
struct PixelColumns {
  double x_lo = 0.0, x_hi = 1.0;
  int count = 900;
  bool log_x = false;
  /// The column of x, clamped to [0, count - 1].
  int Of(double x) const;
};

/// The indices, increasing, of the points of the polyline (x[i], y[i]) that drawing it at
/// `columns` needs: in each column the first, last, lowest and highest point of each stretch of
/// finite points (a non-finite x or y is a gap, kept as one index of it between two stretches).
/// A series whose finite x are not in non-decreasing order is not a trace over x, so every index
/// is kept. At most 4 points per column and stretch, whatever the length of the series.
/// @pre x.size() == y.size()
std::vector<std::size_t> DecimatedIndices(std::span<const double> x, std::span<const double> y,
                                          const PixelColumns& columns);

/// The indices, increasing, of the markers a scatter plot draws apart: of the markers whose centres
/// fall in one pixel (a column of `columns`, one of `rows` equal slices of [y_lo, y_hi]) the first
/// is kept, since the others draw over it to within that pixel. Non-finite points draw nothing.
/// @pre x.size() == y.size()
std::vector<std::size_t> DistinctMarkerIndices(std::span<const double> x, std::span<const double> y,
                                               const PixelColumns& columns, double y_lo,
                                               double y_hi, int rows);

}  // namespace hydroservo
