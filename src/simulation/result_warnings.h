#pragma once
// What a finished run warns of, from its signals: a press cycle that did not hold its force or
// pressed past its band, a piston that hit its end stops, a pump's accumulator that ran empty or
// full. One list for simulate, sweep and Python,
// so that none of them passes such a run off in silence.

#include <string>
#include <vector>

#include "simulation/scenario.h"
#include "simulation/simulator.h"

namespace hydroservo {

/// Each sentence without a "warning:" prefix: "press cycle not_held: ...", "press cycle: the
/// workpiece force peaked at ...", "the piston hit its end stops: ...", "the accumulator ran
/// empty at ...".
/// @pre r.signals holds the run's record.
std::vector<std::string> ResultWarnings(const Scenario& s, const SimulationResult& r);

}  // namespace hydroservo
