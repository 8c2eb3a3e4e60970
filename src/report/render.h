#pragma once

#include <string>
#include <vector>

#include "report/plot.h"

namespace hydroservo {

/// Renders each figure to DIR/NAME.svg and DIR/NAME.png, all in one run of gnuplot; returns the
/// SVG documents in order. Gnuplot's warnings go to stderr with the figure they concern. The files
/// are drawn in a hidden folder in DIR (the script too), each checked complete, then renamed over
/// the earlier ones; the folder is removed however the rendering ends, so a failure or an
/// interrupt keeps the earlier figures.
/// @throws std::runtime_error when gnuplot is missing or fails (naming the figure and quoting
/// gnuplot), or a file is incomplete; InterruptedBySignal (report/child_process.h) when SIGINT,
/// SIGTERM or SIGHUP arrived while gnuplot ran (forwarded to it, and it reaped).
std::vector<std::string> RenderFigures(const std::vector<Figure>& figures, const std::string& dir);

}  // namespace hydroservo
