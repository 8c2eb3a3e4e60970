#pragma once

#include <string>
#include <vector>

#include "io/run_manifest.h"
#include "report/plot.h"

namespace hydroservo {

/// Renders each figure to NAME.svg and NAME.png, all in one run of gnuplot, as files of the run
/// `files` (committed, listed in the folder's manifest, links and modes kept, by its Commit());
/// returns the SVG documents in order. Gnuplot's warnings go to stderr with the figure they
/// concern. The files are drawn in a hidden folder in the run's folder (the script too), each
/// checked complete before it joins the run; the folder is removed however the rendering ends (or
/// by the next run into the folder, when this one is killed), so a failure or an interrupt keeps
/// the earlier figures.
/// @throws std::runtime_error when gnuplot is missing or fails (naming the figure and quoting
/// gnuplot), or a file is incomplete; InterruptedBySignal (report/child_process.h) when SIGINT,
/// SIGTERM or SIGHUP arrived while gnuplot ran (forwarded to it, and it reaped).
std::vector<std::string> RenderFigures(const std::vector<Figure>& figures, RunFiles& files);

}  // namespace hydroservo
