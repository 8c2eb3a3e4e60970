#include "report/csv_figures.h"

#include <algorithm>
#include <charconv>
#include <cmath>

#include "model/signal_names.h"

namespace hydroservo {
namespace {

bool Has(const CsvTable& t, const std::string& name) {
  return std::find(t.names.begin(), t.names.end(), name) != t.names.end();
}

// A column with its not-applicable fields (NaN, or anything not a number) kept as gaps; without
// exceptions, which would cost more than the parse on a long record with gaps.
std::vector<double> Values(const CsvTable& t, const std::string& name) {
  const auto at = std::find(t.names.begin(), t.names.end(), name) - t.names.begin();
  std::vector<double> v;
  v.reserve(t.fields[static_cast<std::size_t>(at)].size());
  for (const std::string& field : t.fields[static_cast<std::size_t>(at)]) {
    const char* begin = field.data();
    const char* end = begin + field.size();
    while (begin < end && *begin == ' ') ++begin;
    double x = std::nan("");
    const auto [stop, ec] = std::from_chars(begin, end, x);
    v.push_back(ec == std::errc() && stop == end ? x : std::nan(""));
  }
  return v;
}

std::vector<double> Scaled(std::vector<double> v, double k) {
  for (double& x : v) x *= k;
  return v;
}

Figure TimeResponses(const CsvTable& t, const std::string& name) {
  const std::vector<double> time = Values(t, signal_name::kTimeS);
  const auto plot = [&](const std::string& title, const std::string& y_label,
                        std::vector<PlotSeries> series) {
    return Plot{title, "time (s)", y_label, std::move(series), false};
  };
  std::vector<PlotSeries> position{
      {"position", time, Scaled(Values(t, signal_name::kPositionM), 1e3)}};
  if (Has(t, signal_name::kReferenceM)) {
    const std::vector<double> r = Scaled(Values(t, signal_name::kReferenceM), 1e3);
    if (std::any_of(r.begin(), r.end(), [](double v) { return std::isfinite(v); }))
      position.insert(position.begin(), {"reference", time, r, false, LineDash::kDashed});
  }
  Figure f{name, {plot("position", "position (mm)", position)}};
  const struct {
    const char* column;
    const char* title;
    const char* label;
    double scale;
  } others[] = {{signal_name::kVelocityMS, "velocity", "velocity (m/s)", 1.0},
                {signal_name::kLoadPressurePa, "load pressure", "P_{L} (MPa)", 1e-6},
                {signal_name::kSpoolPositionM, "spool position", "x_{v} (mm)", 1e3},
                {signal_name::kCommandV, "valve command", "u (V)", 1.0},
                {signal_name::kLoadFlowM3S, "load flow", "Q_{L} (l/min)", 6e4}};
  for (const auto& o : others)
    if (Has(t, o.column))
      f.plots.push_back(
          plot(o.title, o.label, {{o.title, time, Scaled(Values(t, o.column), o.scale)}}));
  // The two-chamber plant's: both chambers in one plot, the piston's and the load's force in one.
  const struct {
    const char *first, *first_label, *second, *second_label;
    const char* title;
    const char* label;
    double scale;
  } pairs[] = {{signal_name::kPistonForceN, "piston, A_{1} P_{1} - A_{2} P_{2}",
                signal_name::kExternalForceN, "external", "forces", "F (kN)", 1e-3},
               {signal_name::kCapPressurePa, "cap chamber", signal_name::kRodPressurePa,
                "rod chamber", "chamber pressures", "P (MPa)", 1e-6}};
  for (const auto& o : pairs)  // each right below the position: pressures, then forces
    if (Has(t, o.first) && Has(t, o.second))
      f.plots.insert(f.plots.begin() + 1,
                     plot(o.title, o.label,
                          {{o.first_label, time, Scaled(Values(t, o.first), o.scale)},
                           {o.second_label, time, Scaled(Values(t, o.second), o.scale)}}));
  return f;
}

Figure BodeFromTable(const CsvTable& t, const std::string& name) {
  const std::vector<double> w = Values(t, "frequency_rad_s");
  Plot mag{"magnitude", "frequency (rad/s)", "magnitude (dB)", {}, true};
  Plot phase{"phase", "frequency (rad/s)", "phase (deg)", {}, true};
  const struct {
    const char* mag;
    const char* phase;
    const char* label;
    bool points;
  } pairs[] = {{"magnitude_db", "phase_deg", "open loop", false},
               {"closed_loop_magnitude_db", "closed_loop_phase_deg", "closed loop", false},
               {"measured_magnitude_db", "measured_phase_deg", "measured", true},
               {"model_magnitude_db", "model_phase_deg", "model", false}};
  for (const auto& p : pairs) {
    if (!Has(t, p.mag)) continue;
    mag.series.push_back({p.label, w, Values(t, p.mag), p.points});
    phase.series.push_back({p.label, w, Values(t, p.phase), p.points});
  }
  return Figure{name, {mag, phase}};
}

}  // namespace

std::optional<Figure> FigureForTable(const CsvTable& table, const std::string& name) {
  if (Has(table, signal_name::kTimeS) && Has(table, signal_name::kPositionM))
    return TimeResponses(table, name);
  if (Has(table, "frequency_rad_s")) return BodeFromTable(table, name);
  return std::nullopt;
}

}  // namespace hydroservo
