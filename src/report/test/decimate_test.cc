#include "report/decimate.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <vector>

#include <gtest/gtest.h>

namespace hydroservo {
namespace {

struct Extremes {
  double lo = INFINITY, hi = -INFINITY;
  std::size_t first = std::numeric_limits<std::size_t>::max(), last = 0;
};

// Per column, over the given indices: the lowest and highest y, the first and last index.
std::map<int, Extremes> PerColumn(const std::vector<double>& x, const std::vector<double>& y,
                                  const std::vector<std::size_t>& indices, const PixelColumns& c) {
  std::map<int, Extremes> out;
  for (std::size_t i : indices) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i])) continue;
    Extremes& e = out[c.Of(x[i])];
    e.lo = std::min(e.lo, y[i]);
    e.hi = std::max(e.hi, y[i]);
    e.first = std::min(e.first, i);
    e.last = std::max(e.last, i);
  }
  return out;
}

std::vector<std::size_t> AllIndices(std::size_t n) {
  std::vector<std::size_t> all(n);
  for (std::size_t i = 0; i < n; ++i) all[i] = i;
  return all;
}

// A random walk with spikes: extremes anywhere, single-sample ones included.
void RandomWalk(std::size_t n, std::vector<double>& x, std::vector<double>& y, bool log_x) {
  std::mt19937_64 rng(20240517);
  std::normal_distribution<double> step(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double v = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    x.push_back(log_x ? std::pow(10.0, -1.0 + 4.0 * static_cast<double>(i) / n)
                      : 1e-3 * static_cast<double>(i));
    v += step(rng);
    y.push_back(u(rng) < 1e-4 ? v + 1e3 * step(rng) : v);
  }
}

void ExpectSameExtremes(const std::vector<double>& x, const std::vector<double>& y,
                        const PixelColumns& c) {
  const std::vector<std::size_t> kept = DecimatedIndices(x, y, c);
  ASSERT_FALSE(kept.empty());
  for (std::size_t k = 1; k < kept.size(); ++k) ASSERT_LT(kept[k - 1], kept[k]);
  EXPECT_EQ(kept.front(), 0u);
  EXPECT_EQ(kept.back(), x.size() - 1);
  EXPECT_LE(kept.size(), 4u * static_cast<std::size_t>(c.count));
  const auto full = PerColumn(x, y, AllIndices(x.size()), c);
  const auto thin = PerColumn(x, y, kept, c);
  ASSERT_EQ(full.size(), thin.size());  // no column lost
  for (const auto& [column, e] : full) {
    const Extremes& t = thin.at(column);
    EXPECT_EQ(t.lo, e.lo) << "column " << column;
    EXPECT_EQ(t.hi, e.hi) << "column " << column;
    EXPECT_EQ(t.first, e.first) << "column " << column;  // where the line enters the column
    EXPECT_EQ(t.last, e.last) << "column " << column;    // and leaves it
  }
}

TEST(Decimate, KeepsEveryColumnsExtremesAndEndpoints) {
  std::vector<double> x, y;
  RandomWalk(300000, x, y, false);
  const PixelColumns c{x.front(), x.back(), 900, false};
  ExpectSameExtremes(x, y, c);
  EXPECT_LT(DecimatedIndices(x, y, c).size(), 3600u);
}

TEST(Decimate, KeepsTheExtremesOfLogColumns) {
  std::vector<double> x, y;
  RandomWalk(100000, x, y, true);
  ExpectSameExtremes(x, y, PixelColumns{x.front(), x.back(), 500, true});
}

TEST(Decimate, AColumnNarrowerThanTheSamplesKeepsEveryPoint) {
  std::vector<double> x, y;
  RandomWalk(5000, x, y, false);
  const PixelColumns c{x.front(), x.back(), 1000, false};  // 5 samples a column, 4 kept each
  ExpectSameExtremes(x, y, c);
  std::vector<double> x2(x.begin(), x.begin() + 3000), y2(y.begin(), y.begin() + 3000);
  EXPECT_EQ(DecimatedIndices(x2, y2, c).size(), 3000u);  // no more than 4 a column: all kept
}

TEST(Decimate, KeepsAGapAsOneMarkerAndTheEndsOfEachStretch) {
  std::vector<double> x, y;
  RandomWalk(100000, x, y, false);
  for (std::size_t i = 40000; i < 40100; ++i) y[i] = std::nan("");
  const PixelColumns c{x.front(), x.back(), 900, false};
  const std::vector<std::size_t> kept = DecimatedIndices(x, y, c);
  std::size_t markers = 0;
  for (std::size_t i : kept) markers += std::isnan(y[i]) ? 1 : 0;
  EXPECT_EQ(markers, 1u);
  const std::set<std::size_t> set(kept.begin(), kept.end());
  EXPECT_TRUE(set.count(39999));  // the last point before the gap
  EXPECT_TRUE(set.count(40100));  // the first after it
  const auto full = PerColumn(x, y, AllIndices(x.size()), c);
  const auto thin = PerColumn(x, y, kept, c);
  for (const auto& [column, e] : full) {
    EXPECT_EQ(thin.at(column).lo, e.lo);
    EXPECT_EQ(thin.at(column).hi, e.hi);
  }
}

TEST(Decimate, KeepsEveryPointOfACurveThatIsNoTraceOverX) {
  std::vector<double> x, y;
  for (int i = 0; i < 20000; ++i) {  // a circle: x goes back and forth
    x.push_back(std::cos(1e-3 * i));
    y.push_back(std::sin(1e-3 * i));
  }
  EXPECT_EQ(DecimatedIndices(x, y, PixelColumns{-1.0, 1.0, 100, false}).size(), x.size());
}

TEST(Decimate, KeepsOneMarkerPerPixelTheFirstDrawnThere) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<double> x, y;
  for (int i = 0; i < 50000; ++i) {
    x.push_back(9.19 * (1.0 + 0.1 * n(rng)));
    y.push_back(0.3 + 0.01 * n(rng));
  }
  x[10] = std::nan("");
  const PixelColumns c{*std::min_element(x.begin() + 11, x.end()), 12.5, 300, false};
  const PixelColumns rows{0.25, 0.35, 100, false};
  const std::vector<std::size_t> kept = DistinctMarkerIndices(x, y, c, 0.25, 0.35, 100);
  std::map<std::pair<int, int>, std::size_t> first;  // the reference: each pixel's first marker
  for (std::size_t i = 0; i < x.size(); ++i)
    if (std::isfinite(x[i])) first.emplace(std::make_pair(c.Of(x[i]), rows.Of(y[i])), i);
  std::set<std::size_t> expected;
  for (const auto& [pixel, i] : first) expected.insert(i);
  EXPECT_EQ(std::vector<std::size_t>(expected.begin(), expected.end()), kept);
  EXPECT_LT(kept.size(), x.size() / 3);  // a dense cloud: most markers hide under others
}

}  // namespace
}  // namespace hydroservo
