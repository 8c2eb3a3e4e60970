#include "report/csv_figures.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <string_view>
#include <utility>
#include <vector>

#include "io/csv_table.h"
#include "model/signal_names.h"

namespace hydroservo {
namespace {

// The columns a figure draws, read a row at a time: each field as a number, a not-applicable
// one (NaN, or anything not a number) kept as a gap; without exceptions, which would cost more
// than the parse on a long record with gaps.
class Columns {
 public:
  Columns(CsvRowReader& rows, const std::vector<std::string>& wanted) {
    std::vector<std::size_t> at;
    std::vector<std::vector<double>*> into;
    for (const std::string& name : wanted) {
      const auto it = std::find(rows.names().begin(), rows.names().end(), name);
      if (it == rows.names().end() || values_.count(name)) continue;
      at.push_back(static_cast<std::size_t>(it - rows.names().begin()));
      into.push_back(&values_[name]);
      into.back()->reserve(rows.rows_at_most());
    }
    std::vector<std::string_view> fields;
    int line = 0;
    while (rows.Next(fields, line))
      for (std::size_t c = 0; c < at.size(); ++c) into[c]->push_back(Number(fields[at[c]]));
    for (auto& [name, v] : values_) v.shrink_to_fit();
  }

  bool Has(const std::string& name) const { return values_.count(name) != 0; }
  /// The column, shared (the time of each series).
  const std::vector<double>& Get(const std::string& name) const { return values_.at(name); }
  /// The column, taken out: a column drawn once need not be copied.
  std::vector<double> Take(const std::string& name) { return std::move(values_.at(name)); }

 private:
  static double Number(std::string_view field) {
    const char* begin = field.data();
    const char* end = begin + field.size();
    while (begin < end && *begin == ' ') ++begin;
    double x = std::nan("");
    const auto [stop, ec] = std::from_chars(begin, end, x);
    return ec == std::errc() && stop == end ? x : std::nan("");
  }

  std::map<std::string, std::vector<double>> values_;
};

bool Has(const std::vector<std::string>& names, const std::string& name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

std::vector<double> Scaled(std::vector<double> v, double k) {
  for (double& x : v) x *= k;
  return v;
}

// Drawn below, as TimeResponses draws them: (column, title, label, scale).
struct OneColumnPlot {
  const char* column;
  const char* title;
  const char* label;
  double scale;
};
constexpr OneColumnPlot kOneColumnPlots[] = {
    {signal_name::kVelocityMS, "velocity", "velocity (m/s)", 1.0},
    {signal_name::kLoadPressurePa, "load pressure", "P_{L} (MPa)", 1e-6},
    {signal_name::kSpoolPositionM, "spool position", "x_{v} (mm)", 1e3},
    {signal_name::kCommandV, "valve command", "u (V)", 1.0},
    {signal_name::kLoadFlowM3S, "load flow", "Q_{L} (l/min)", 6e4}};
// The two-chamber plant's: both chambers in one plot, the piston's and the load's force in one.
struct TwoColumnPlot {
  const char *first, *first_label, *second, *second_label;
  const char* title;
  const char* label;
  double scale;
};
constexpr TwoColumnPlot kTwoColumnPlots[] = {
    {signal_name::kPistonForceN, "piston, A_{1} P_{1} - A_{2} P_{2}", signal_name::kExternalForceN,
     "external", "forces", "F (kN)", 1e-3},
    {signal_name::kCapPressurePa, "cap chamber", signal_name::kRodPressurePa, "rod chamber",
     "chamber pressures", "P (MPa)", 1e-6}};

// A supply unit's flows into and out of its node, drawn in one plot: (column, label).
constexpr std::pair<const char*, const char*> kSupplyFlows[] = {
    {signal_name::kPumpFlowM3S, "pump"},
    {signal_name::kReliefFlowM3S, "relief valve"},
    {signal_name::kValveSupplyFlowM3S, "servo valve"}};

std::optional<Figure> TimeResponses(CsvRowReader& rows, const std::string& name) {
  std::vector<std::string> wanted{signal_name::kTimeS, signal_name::kPositionM,
                                  signal_name::kReferenceM};
  for (const auto& o : kOneColumnPlots) wanted.push_back(o.column);
  for (const auto& o : kTwoColumnPlots) wanted.push_back(o.first), wanted.push_back(o.second);
  wanted.push_back(signal_name::kSupplyPressurePa);
  for (const auto& flow : kSupplyFlows) wanted.push_back(flow.first);
  Columns t(rows, wanted);
  const std::vector<double>& time = t.Get(signal_name::kTimeS);
  if (time.empty()) return std::nullopt;  // a header alone: nothing to draw
  // Each plot thinned as it is made: at most a few thousand points of each column stay.
  const auto plot = [&](const std::string& title, const std::string& y_label,
                        std::vector<PlotSeries> series) {
    Plot p{title, "time (s)", y_label, std::move(series), false};
    ThinToPixels(p);
    return p;
  };
  std::vector<PlotSeries> position;
  position.push_back({"position", time, Scaled(t.Take(signal_name::kPositionM), 1e3)});
  if (t.Has(signal_name::kReferenceM)) {
    std::vector<double> r = Scaled(t.Take(signal_name::kReferenceM), 1e3);
    if (std::any_of(r.begin(), r.end(), [](double v) { return std::isfinite(v); }))
      position.insert(position.begin(),
                      {"reference", time, std::move(r), false, LineDash::kDashed});
  }
  Figure f{name, {plot("position", "position (mm)", std::move(position))}};
  // The two-chamber plant's load pressure is P1 - P2 (its areas differ: not the paper's P_L).
  const bool chambers = t.Has(signal_name::kCapPressurePa);
  for (const auto& o : kOneColumnPlots) {
    if (!t.Has(o.column)) continue;
    const bool difference = chambers && o.column == std::string_view(signal_name::kLoadPressurePa);
    const std::string title = difference ? "load pressure, P_{1} - P_{2}" : o.title;
    f.plots.push_back(plot(title, difference ? "P_{1} - P_{2} (MPa)" : o.label,
                           {{title, time, Scaled(t.Take(o.column), o.scale)}}));
  }
  for (const auto& o : kTwoColumnPlots)  // each right below the position: pressures, then forces
    if (t.Has(o.first) && t.Has(o.second))
      f.plots.insert(f.plots.begin() + 1,
                     plot(o.title, o.label,
                          {{o.first_label, time, Scaled(t.Take(o.first), o.scale)},
                           {o.second_label, time, Scaled(t.Take(o.second), o.scale)}}));
  // A supply unit's: its pressure, and the flows into and out of its node.
  if (t.Has(signal_name::kSupplyPressurePa)) {
    f.plots.push_back(
        plot("supply pressure", "p_{s} (MPa)",
             {{"supply", time, Scaled(t.Take(signal_name::kSupplyPressurePa), 1e-6)}}));
    std::vector<PlotSeries> flows;
    for (const auto& [column, label] : kSupplyFlows)
      if (t.Has(column)) flows.push_back({label, time, Scaled(t.Take(column), 6e4)});
    if (!flows.empty()) f.plots.push_back(plot("supply flows", "Q (l/min)", std::move(flows)));
  }
  return f;
}

std::optional<Figure> BodeFromTable(CsvRowReader& rows, const std::string& name) {
  const struct {
    const char* mag;
    const char* phase;
    const char* label;
    bool points;
  } pairs[] = {{"magnitude_db", "phase_deg", "open loop", false},
               {"closed_loop_magnitude_db", "closed_loop_phase_deg", "closed loop", false},
               {"measured_magnitude_db", "measured_phase_deg", "measured", true},
               {"model_magnitude_db", "model_phase_deg", "model", false}};
  std::vector<std::string> wanted{"frequency_rad_s"};
  for (const auto& p : pairs) wanted.push_back(p.mag), wanted.push_back(p.phase);
  Columns t(rows, wanted);
  const std::vector<double>& w = t.Get("frequency_rad_s");
  // A header alone: identify's Bode file of a time-domain fit, which has no measured lines.
  if (w.empty()) return std::nullopt;
  Plot mag{"magnitude", "frequency (rad/s)", "magnitude (dB)", {}, true};
  Plot phase{"phase", "frequency (rad/s)", "phase (deg)", {}, true};
  for (const auto& p : pairs) {
    if (!t.Has(p.mag)) continue;
    mag.series.push_back({p.label, w, t.Take(p.mag), p.points});
    phase.series.push_back(
        {p.label, w, t.Has(p.phase) ? t.Take(p.phase) : std::vector<double>{}, p.points});
  }
  return Figure{name, {mag, phase}};
}

}  // namespace

std::optional<Figure> FigureForCsvFile(const std::string& path, const std::string& name) {
  CsvRowReader rows(path);
  if (Has(rows.names(), signal_name::kTimeS) && Has(rows.names(), signal_name::kPositionM))
    return TimeResponses(rows, name);
  if (Has(rows.names(), "frequency_rad_s")) return BodeFromTable(rows, name);
  return std::nullopt;
}

}  // namespace hydroservo
