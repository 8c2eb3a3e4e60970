#pragma once
// Plots drawn by gnuplot (Debian's gnuplot-nox), not by a plotting engine of our own: hydroservo
// describes the figure, gnuplot draws it as SVG (for documents and the HTML report) or PNG.
//
// Text (titles, axis labels, legend entries) is literal but for two marks: "_{tm}" is a subscript
// and "^{2}" a superscript, so "C_{tm}" reads C with subscript tm and a key name such as
// "plant.mass_kg" reads as it is written.

#include <string>
#include <vector>

namespace hydroservo {

enum class LineDash { kSolid, kDashed, kDotted, kDashDot };

struct PlotSeries {
  std::string label;
  std::vector<double> x, y;  ///< a non-finite x or y is a gap in the line
  bool points = false;       ///< markers (measured data) instead of a line; one per pixel drawn
  LineDash dash = LineDash::kSolid;
};

struct Plot {
  std::string title;
  std::string x_label;  ///< with its unit, "time (s)"
  std::string y_label;
  std::vector<PlotSeries> series;
  bool log_x = false;
  bool legend = true;  ///< off for a family of many lines
};

/// A figure of several plots stacked vertically (a Bode diagram: magnitude above phase), all with
/// the same plot width, so that their time or frequency axes line up.
struct Figure {
  std::string name;  ///< file stem, "step_response"
  std::vector<Plot> plots;
};

/// Figures are this wide, and each of their stacked plots this high, in pixels (SVG and PNG).
inline constexpr int kFigureWidthPx = 900;
inline constexpr int kPlotHeightPx = 330;

/// The plot with each line's points thinned to those GnuplotScript draws of it (report/decimate.h,
/// over the plot's own pixel columns), so that a reader of a long record need not keep the rest:
/// the script drawn from it is the one drawn from the whole series. Markers are kept as they are.
void ThinToPixels(Plot& p);

/// The gnuplot text of a label: the marks above kept, every other special character of gnuplot's
/// enhanced text escaped, in double quotes.
std::string GnuplotText(const std::string& text);

/// The text without the marks, as a table or plain text shows it: "C_{tm}" reads "C_tm".
std::string PlainText(const std::string& text);

/// One gnuplot script that draws every figure to DIR/NAME.svg and DIR/NAME.png: each series' data
/// once, inline, thinned to what the figure's pixel columns show (report/decimate.h). Before each
/// figure it prints "hydroservo figure NAME" to gnuplot's stderr, so a failure can be named.
std::string GnuplotScript(const std::vector<Figure>& figures, const std::string& dir);

}  // namespace hydroservo
