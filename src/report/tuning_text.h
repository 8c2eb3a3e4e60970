#pragma once
// tune's result in words: the simulation check's summary and failure, rendered from its struct
// for the CLI's report and Python alike.

#include <string>

#include "study/tuning.h"

namespace hydroservo {

/// What the check ran and, when it passed, what it found: "the tuned gains and every gain x1.41
/// (half the 6 dB gain-margin floor) on the scenario's step and the press stroke, each held 1 s at
/// its end: no sustained oscillation". Empty when it did not run.
std::string SimulationCheckSummary(const SimulationCheck& check);

/// Why a failed check makes the result infeasible ("by simulation, with the tuned gains the
/// scenario's step ends in a sustained oscillation of ..."); empty when it passed.
std::string SimulationCheckFailure(const SimulationCheck& check);

/// Every reason the result is not feasible: the failed margin constraints, else the simulation
/// check's failure; empty when feasible.
std::string TuningInfeasibility(const TuningResult& r);

}  // namespace hydroservo
