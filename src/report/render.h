#pragma once

#include <string>
#include <vector>

#include "report/plot.h"

namespace hydroservo {

/// Renders each figure to DIR/NAME.svg and DIR/NAME.png; returns the SVG documents in order.
/// @throws std::runtime_error when gnuplot fails or a file cannot be written.
std::vector<std::string> RenderFigures(const std::vector<Figure>& figures, const std::string& dir);

}  // namespace hydroservo
