#pragma once
// tune's result in words: how the search ended, the simulation check's summary and failure,
// rendered from the result's enums and structs for the CLI's report and Python alike.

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

/// How the search ended, in words: "the search converged", "the evaluation limit was reached;
/// the best point within the floors is kept", "no feasible gains within 150 evaluations: ...".
std::string SearchSummary(const TuningResult& r);

/// Every reason the result is not feasible: the failed margin constraints, else the simulation
/// check's failure; empty when feasible.
std::string TuningInfeasibility(const TuningResult& r);

}  // namespace hydroservo
