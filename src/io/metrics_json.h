#pragma once

#include <nlohmann/json.hpp>

#include "simulation/force_metrics.h"
#include "simulation/metrics.h"
#include "simulation/solver_options.h"

namespace hydroservo {

/// metrics.json: the run's metrics (null where one does not apply) and the solver's counters.
nlohmann::ordered_json MetricsToJson(const RunMetrics& m, const SolverCounters& c,
                                     SolverMethod method);

/// metrics.json's "chambers": a two-chamber run's pressures and forces, its dwell null when none.
nlohmann::ordered_json ForceMetricsToJson(const ForceMetrics& m);

}  // namespace hydroservo
