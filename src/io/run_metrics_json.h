#pragma once
// metrics.json of one run as `simulate` writes it and the Python module returns it: one place, so
// that the two cannot drift apart.

#include <optional>

#include <nlohmann/json.hpp>

#include "control/firmware_gains.h"
#include "simulation/metrics.h"
#include "simulation/scenario.h"
#include "simulation/simulator.h"

namespace hydroservo {

/// The run's metrics and solver counters, the controller with every gain it ran with (and the
/// firmware's quantization when it ran), and a two-chamber run's chamber pressures and forces.
nlohmann::ordered_json RunMetricsJson(const Scenario& s, const SimulationResult& r,
                                      const RunMetrics& m);

}  // namespace hydroservo
