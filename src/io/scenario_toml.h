#pragma once
// A scenario written as a scenario file: every key explicit, so that the file reproduces the run
// whatever the reader's defaults become.

#include <string>

#include "simulation/scenario.h"

namespace hydroservo {

/// The TOML text that ParseScenario reads back as `s`: each number written with the shortest
/// digits that round-trip, so a run of the file is bit-identical to a run of `s`.
/// @throws std::invalid_argument for what a scenario file cannot say: a multisine or chirp
///         reference, a scaled reference, an absolute_tolerance_scale other than 1.
std::string ScenarioToToml(const Scenario& s);

}  // namespace hydroservo
