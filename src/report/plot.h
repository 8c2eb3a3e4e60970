#pragma once
// Plots drawn by gnuplot (Debian's gnuplot-nox), not by a plotting engine of our own: hydroservo
// describes the figure, gnuplot draws it as SVG (for documents and the HTML report) or PNG.

#include <string>
#include <vector>

namespace hydroservo {

struct PlotSeries {
  std::string label;
  std::vector<double> x, y;
  bool points = false;  ///< markers (measured data) instead of a line
  bool dashed = false;
};

struct Plot {
  std::string title;
  std::string x_label;  ///< with its unit, "time (s)"
  std::string y_label;
  std::vector<PlotSeries> series;
  bool log_x = false;
  bool legend = true;  ///< off for a family of many lines
};

/// A figure of several plots stacked vertically (a Bode diagram: magnitude above phase).
struct Figure {
  std::string name;  ///< file stem, "step_response"
  std::vector<Plot> plots;
};

enum class ImageFormat { kSvg, kPng };

/// The gnuplot script that draws the figure to `output_path`, data inline.
std::string GnuplotScript(const Figure& f, ImageFormat format, const std::string& output_path);

/// Runs gnuplot on the figure.
/// @throws std::runtime_error when gnuplot is missing or fails, naming the figure.
void RenderFigure(const Figure& f, ImageFormat format, const std::string& output_path);

}  // namespace hydroservo
