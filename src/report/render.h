#pragma once

#include <string>
#include <vector>

#include "report/plot.h"

namespace hydroservo {

/// Renders each figure to DIR/NAME.svg and DIR/NAME.png, all in one run of gnuplot; returns the
/// SVG documents in order. Gnuplot's warnings go to stderr with the figure they concern.
/// @throws std::runtime_error when gnuplot is missing or fails (naming the figure and quoting
/// gnuplot), or a file cannot be read back.
std::vector<std::string> RenderFigures(const std::vector<Figure>& figures, const std::string& dir);

}  // namespace hydroservo
