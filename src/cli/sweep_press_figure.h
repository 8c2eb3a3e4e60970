#pragma once
// The summary figure of a sweep of press cycles, which have no step for the rise, overshoot and
// settling panels: each run's peak workpiece force and worst force error against the first varied
// key, beside the nominal setpoint and its band, and the chambers' peak pressures; the verdicts
// counted in the first panel's title. A few numbers per run, as the step summary.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "report/plot.h"
#include "simulation/force_metrics.h"

namespace hydroservo::cli {

/// A press cycle's numbers as sweep.csv holds them (press_peak_force_n, press_worst_error_n,
/// max_cap_pressure_pa, max_rod_pressure_pa, press_verdict).
struct PressPoint {
  std::optional<double> peak_force_n, worst_error_n, max_cap_pressure_pa, max_rod_pressure_pa;
  std::string verdict;
};

class PressSummaryFigure {
 public:
  /// @param nominal the nominal scenario's dwell (PressDwell): its force and band are drawn;
  /// nullopt when the nominal scenario is no press cycle (nothing is drawn of a band then).
  explicit PressSummaryFigure(std::optional<DwellWindow> nominal) : nominal_(std::move(nominal)) {}

  /// A run at the first varied key's value x; a run with no verdict (no press cycle, failed) is
  /// left out.
  void Add(double x, const PressPoint& p);
  bool empty() const { return count_ == 0; }
  /// The three panels, x labelled by the key.
  std::vector<Plot> Plots(const std::string& x_label) const;

 private:
  std::optional<DwellWindow> nominal_;
  PlotSeries peak_{"peak workpiece force", {}, {}, true};
  PlotSeries error_{"worst force error", {}, {}, true};
  PlotSeries cap_{"cap side", {}, {}, true};
  PlotSeries rod_{"rod side", {}, {}, true};
  std::map<std::string, long> verdicts_;
  long count_ = 0;
  double x_low_ = 0.0, x_high_ = 0.0;
};

}  // namespace hydroservo::cli
