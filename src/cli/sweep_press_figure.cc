#include "cli/sweep_press_figure.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

namespace hydroservo::cli {
namespace {

void Put(PlotSeries& s, double x, const std::optional<double>& y, double scale = 1.0) {
  if (!y || !std::isfinite(*y)) return;
  s.x.push_back(x);
  s.y.push_back(*y * scale);
}

// A horizontal line across the runs' x range.
PlotSeries Level(std::string label, double x_low, double x_high, double y, LineDash dash) {
  return {std::move(label), {x_low, x_high}, {y, y}, false, dash};
}

}  // namespace

void PressSummaryFigure::Add(double x, const PressPoint& p) {
  if (p.verdict.empty()) return;
  x_low_ = count_ == 0 ? x : std::min(x_low_, x);
  x_high_ = count_ == 0 ? x : std::max(x_high_, x);
  ++count_;
  ++verdicts_[p.verdict];
  Put(peak_, x, p.peak_force_n);
  Put(error_, x, p.worst_error_n);
  Put(cap_, x, p.max_cap_pressure_pa, 1e-6);
  Put(rod_, x, p.max_rod_pressure_pa, 1e-6);
}

std::vector<Plot> PressSummaryFigure::Plots(const std::string& x_label) const {
  std::string counts;
  for (const char* kind : {"held", "not_held", "not_reached"})
    if (verdicts_.count(kind)) counts += fmt::format(", {} {}", verdicts_.at(kind), kind);
  Plot force{"press cycles: " + (counts.empty() ? std::string("none") : counts.substr(2)),
             x_label,
             "force (N)",
             {peak_}};
  Plot error{"worst workpiece force error over the dwell", x_label, "|F - F_{set}| (N)", {error_}};
  if (nominal_) {
    const double f = nominal_->force_n, band = nominal_->band_n;
    force.series.push_back(
        Level(fmt::format("setpoint {:g} N (nominal)", f), x_low_, x_high_, f, LineDash::kDashed));
    constexpr double kGap = std::numeric_limits<double>::quiet_NaN();
    // Both edges of the band as one line with a gap (a NaN) between them: one colour, one key.
    PlotSeries edges =
        Level(fmt::format("band +-{:g} N", band), x_low_, x_high_, f + band, LineDash::kDotted);
    edges.x.insert(edges.x.end(), {kGap, x_low_, x_high_});
    edges.y.insert(edges.y.end(), {kGap, f - band, f - band});
    force.series.push_back(edges);
    error.series.push_back(
        Level(fmt::format("band {:g} N", band), x_low_, x_high_, band, LineDash::kDotted));
  }
  Plot chambers{"peak chamber pressures", x_label, "pressure (MPa)", {cap_, rod_}};
  return {force, error, chambers};
}

}  // namespace hydroservo::cli
