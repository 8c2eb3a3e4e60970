#include "report/plot.h"

#include <cmath>
#include <cstdio>
#include <iterator>
#include <map>
#include <stdexcept>

#include <fmt/format.h>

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

}  // namespace

std::string GnuplotScript(const Figure& f, ImageFormat format, const std::string& output_path) {
  const int height = 330 * static_cast<int>(f.plots.size()) + 40;
  std::string s;
  if (format == ImageFormat::kSvg) {
    s += fmt::format("set terminal svg size 900,{} dynamic font 'sans,12' background '#ffffff'\n",
                     height);
  } else {
    s += fmt::format("set terminal pngcairo size 900,{} font 'sans,10'\n", height);
  }
  s += fmt::format("set output {}\n", Quoted(output_path));
  s += "set grid lc rgb '#dddddd'\nset key outside right top box opaque\nset tics nomirror\n";
  s += fmt::format("set multiplot layout {},1\n", f.plots.size());
  // One colour per label across the figure, so a line keeps its colour from plot to plot.
  static constexpr const char* kPalette[] = {"#0072b2", "#d55e00", "#009e73", "#cc79a7",
                                             "#e69f00", "#56b4e9", "#000000", "#f0e442"};
  std::map<std::string, std::size_t> colour;
  int block = 0;
  for (const Plot& p : f.plots) {
    s += fmt::format("set title {}\nset xlabel {}\nset ylabel {}\n", Quoted(p.title),
                     Quoted(p.x_label), Quoted(p.y_label));
    s += p.legend ? "set key\n" : "unset key\n";
    s += p.log_x ? "set logscale x\nset format x '10^{%L}'\n"
                 : "unset logscale x\nset format x '% h'\n";
    std::string plot = "plot ";
    for (std::size_t i = 0; i < p.series.size(); ++i) {
      const PlotSeries& series = p.series[i];
      const std::string name = fmt::format("$d{}", block++);
      s += name + " << EOD\n";
      for (std::size_t k = 0; k < series.x.size(); ++k)
        if (std::isfinite(series.x[k]) && std::isfinite(series.y[k]))
          s += fmt::format("{} {}\n", series.x[k], series.y[k]);
      s += "EOD\n";
      const std::size_t c = colour.emplace(series.label, colour.size()).first->second;
      plot += fmt::format("{}{} using 1:2 with {} lw 2 {} lc rgb '{}' title {}", i ? ", " : "",
                          name, series.points ? "points pt 7 ps 0.8" : "lines",
                          series.dashed ? "dt 2" : "dt 1", kPalette[c % std::size(kPalette)],
                          Quoted(series.label));
    }
    s += plot + "\n";
  }
  s += "unset multiplot\nset output\n";
  return s;
}

void RenderFigure(const Figure& f, ImageFormat format, const std::string& output_path) {
  const std::string script = GnuplotScript(f, format, output_path);
  FILE* pipe = popen("gnuplot 2>&1", "w");
  if (pipe == nullptr)
    throw std::runtime_error(fmt::format("figure {}: cannot start gnuplot", f.name));
  std::fwrite(script.data(), 1, script.size(), pipe);
  const int status = pclose(pipe);
  if (status != 0)
    throw std::runtime_error(fmt::format(
        "figure {}: gnuplot failed (status {}); is it installed? scripts/setup.sh installs "
        "gnuplot-nox",
        f.name, status));
}

}  // namespace hydroservo
