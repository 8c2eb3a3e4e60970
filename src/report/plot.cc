#include "report/plot.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iterator>
#include <map>

#include <fmt/format.h>

#include "report/decimate.h"

namespace hydroservo {
namespace {

// Gnuplot strings in double quotes: escape the quote and the backslash.
std::string Quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

// The characters a reader sees of a label: the marks' braces do not count.
std::size_t ShownLength(const std::string& text) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if ((text[i] == '_' || text[i] == '^') && i + 1 < text.size() && text[i + 1] == '{') {
      ++i;
      continue;
    }
    if (text[i] == '}') continue;
    if ((static_cast<unsigned char>(text[i]) & 0xC0) != 0x80) ++n;  // one per UTF-8 character
  }
  return n;
}

const char* DashType(LineDash d) {
  switch (d) {
    case LineDash::kDashed:
      return "dt (10,6)";
    case LineDash::kDotted:
      return "dt (2,4)";
    case LineDash::kDashDot:
      return "dt (12,5,2,5)";
    case LineDash::kSolid:
      break;
  }
  return "dt solid";
}

// The pixels of one plot: columns for its lines (two per pixel: a browser zoomed to 200 % or a
// high-density screen still finds each column's extremes) and pixels for its markers, over the
// range its autoscale covers at least (its series' finite values, x > 0 on a log axis).
struct PlotPixels {
  PixelColumns lines, markers;
  double y_lo = 0.0, y_hi = 1.0;
  int rows = kPlotHeightPx;
};

PlotPixels PixelsOf(const Plot& p) {
  double lo = INFINITY, hi = -INFINITY, y_lo = INFINITY, y_hi = -INFINITY;
  for (const PlotSeries& s : p.series)
    for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i)
      if (std::isfinite(s.x[i]) && std::isfinite(s.y[i]) && (!p.log_x || s.x[i] > 0.0)) {
        lo = std::min(lo, s.x[i]);
        hi = std::max(hi, s.x[i]);
        y_lo = std::min(y_lo, s.y[i]);
        y_hi = std::max(y_hi, s.y[i]);
      }
  PlotPixels px;
  px.lines = {0.0, 1.0, 2 * kFigureWidthPx, p.log_x};
  px.markers = {0.0, 1.0, kFigureWidthPx, p.log_x};
  if (lo <= hi) {
    px.lines.x_lo = px.markers.x_lo = lo;
    px.lines.x_hi = px.markers.x_hi = hi;
    px.y_lo = y_lo;
    px.y_hi = y_hi;
  }
  return px;
}

}  // namespace

void ThinToPixels(Plot& p) {
  const PlotPixels columns = PixelsOf(p);
  for (PlotSeries& series : p.series) {
    if (series.points) continue;
    const std::size_t n = std::min(series.x.size(), series.y.size());
    const std::vector<std::size_t> kept =
        DecimatedIndices(std::span<const double>(series.x.data(), n),
                         std::span<const double>(series.y.data(), n), columns.lines);
    std::vector<double> x, y;
    x.reserve(kept.size());
    y.reserve(kept.size());
    for (std::size_t i : kept) x.push_back(series.x[i]), y.push_back(series.y[i]);
    series.x = std::move(x);
    series.y = std::move(y);
  }
}

namespace {

void AppendData(std::string& s, const PlotSeries& series, const PlotPixels& columns) {
  const std::size_t n = std::min(series.x.size(), series.y.size());
  const std::span<const double> x(series.x.data(), n), y(series.y.data(), n);
  std::vector<std::size_t> kept;
  if (series.points) {
    kept = DistinctMarkerIndices(x, y, columns.markers, columns.y_lo, columns.y_hi, columns.rows);
  } else {
    kept = DecimatedIndices(x, y, columns.lines);
  }
  auto out = std::back_inserter(s);
  bool gap = true;  // no blank line before the first point
  for (std::size_t i : kept) {
    if (std::isfinite(x[i]) && std::isfinite(y[i])) {
      fmt::format_to(out, "{} {}\n", x[i], y[i]);
      gap = false;
    } else if (!gap) {
      s += '\n';  // gnuplot breaks the line at a blank line
      gap = true;
    }
  }
}

// The plots of one figure, drawn from the datablocks $f<figure>_<series> defined before.
void AppendPlots(std::string& s, const Figure& f, int figure) {
  // One colour per label across the figure, so a line keeps its colour from plot to plot.
  static constexpr const char* kPalette[] = {"#0072b2", "#d55e00", "#009e73", "#cc79a7",
                                             "#e69f00", "#56b4e9", "#000000", "#f0e442"};
  std::map<std::string, std::size_t> colour;
  // Every plot of the figure gets the same margins, so that their axes line up: the left one
  // holds the tick labels and the axis label, the right one the longest legend entry.
  std::size_t longest = 0;
  for (const Plot& p : f.plots)
    if (p.legend)
      for (const PlotSeries& series : p.series)
        longest = std::max(longest, ShownLength(series.label));
  // The entry, its sample line (4 characters) and the gaps and box around them; the browser test
  // checks that no entry is cut off at the figure's edge.
  const int right = longest == 0 ? 3 : static_cast<int>(longest) + 9;
  fmt::format_to(std::back_inserter(s), "set lmargin 12\nset rmargin {}\n", right);
  fmt::format_to(std::back_inserter(s), "set multiplot layout {},1\n", f.plots.size());
  int block = 0;
  for (const Plot& p : f.plots) {
    s += fmt::format("set title {}\nset xlabel {}\nset ylabel {}\n", GnuplotText(p.title),
                     GnuplotText(p.x_label), GnuplotText(p.y_label));
    s += p.legend ? "set key\n" : "unset key\n";
    s += p.log_x ? "set logscale x\nset format x '10^{%L}'\n"
                 : "unset logscale x\nset format x '% h'\n";
    std::string plot = "plot ";
    for (std::size_t i = 0; i < p.series.size(); ++i) {
      const PlotSeries& series = p.series[i];
      const std::size_t c = colour.emplace(series.label, colour.size()).first->second;
      plot += fmt::format("{}$f{}_{} using 1:2 with {} lc rgb '{}' title {}", i ? ", " : "", figure,
                          block++,
                          series.points ? std::string("points pt 7 ps 0.8")
                                        : fmt::format("lines lw 2 {}", DashType(series.dash)),
                          kPalette[c % std::size(kPalette)], GnuplotText(series.label));
    }
    s += plot + "\n";
  }
  s += "unset multiplot\nset output\n";
}

}  // namespace

std::string GnuplotText(const std::string& text) {
  std::string out;
  int depth = 0;  // inside a mark's braces
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if ((c == '_' || c == '^') && i + 1 < text.size() && text[i + 1] == '{') {
      out += c;
      out += '{';
      ++i;
      ++depth;
    } else if (c == '}' && depth > 0) {
      out += c;
      --depth;
    } else if (c == '_' || c == '^' || c == '@' || c == '&' || c == '~' || c == '{' || c == '}' ||
               c == '\\') {
      out += '\\';  // enhanced text's escape; Quoted doubles it for the double-quoted string
      out += c;
    } else {
      out += c;
    }
  }
  return Quoted(out);
}

std::string PlainText(const std::string& text) {
  std::string out;
  int depth = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if ((text[i] == '_' || text[i] == '^') && i + 1 < text.size() && text[i + 1] == '{') {
      out += text[i++];
      ++depth;
    } else if (text[i] == '}' && depth > 0) {
      --depth;
    } else {
      out += text[i];
    }
  }
  return out;
}

std::string GnuplotScript(const std::vector<Figure>& figures, const std::string& dir) {
  std::string s =
      "set grid lc rgb '#dddddd'\nset key outside right top box opaque\n"
      "set tics nomirror\n";
  for (std::size_t n = 0; n < figures.size(); ++n) {
    const Figure& f = figures[n];
    fmt::format_to(std::back_inserter(s), "print {}\n", Quoted("hydroservo figure " + f.name));
    int block = 0;
    for (const Plot& p : f.plots) {
      const PlotPixels columns = PixelsOf(p);
      for (const PlotSeries& series : p.series) {
        fmt::format_to(std::back_inserter(s), "$f{}_{} << EOD\n", n, block++);
        AppendData(s, series, columns);
        s += "EOD\n";
      }
    }
    const int height = kPlotHeightPx * static_cast<int>(f.plots.size()) + 40;
    const std::filesystem::path stem = std::filesystem::path(dir) / f.name;
    fmt::format_to(std::back_inserter(s),
                   "set terminal svg size {},{} dynamic enhanced font 'sans,12' background "
                   "'#ffffff'\nset output {}\n",
                   kFigureWidthPx, height, Quoted(stem.string() + ".svg"));
    AppendPlots(s, f, static_cast<int>(n));
    fmt::format_to(std::back_inserter(s),
                   "set terminal pngcairo size {},{} enhanced font 'sans,10'\nset output {}\n",
                   kFigureWidthPx, height, Quoted(stem.string() + ".png"));
    AppendPlots(s, f, static_cast<int>(n));
  }
  return s;
}

}  // namespace hydroservo
