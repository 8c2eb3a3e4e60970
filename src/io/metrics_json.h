#pragma once

#include <nlohmann/json.hpp>

#include "control/firmware_gains.h"
#include "control/processor_load.h"
#include "simulation/controller_descriptors.h"
#include "simulation/energy_balance.h"
#include "simulation/force_metrics.h"
#include "simulation/metrics.h"
#include "simulation/named_values.h"
#include "simulation/scenario.h"
#include "simulation/solver_options.h"

namespace hydroservo {

/// metrics.json: the run's metrics (null where one does not apply) and the solver's counters;
/// `method` is the one that ran (SolverCounters::method); the Jacobians only for rosenbrock and
/// bdf, the restarts only for bdf.
nlohmann::ordered_json MetricsToJson(const RunMetrics& m, const SolverCounters& c,
                                     SolverMethod method);

/// metrics.json's "chambers": a two-chamber run's pressures and forces, its dwell null when none.
nlohmann::ordered_json ForceMetricsToJson(const ForceMetrics& m);
/// metrics.json's "press": the verdict ("held", "not_reached", "not_held"), the entry it counts
/// from, the worst excursion and when (null where there is none), and the reason.
nlohmann::ordered_json PressVerdictToJson(const PressVerdict& v);
/// metrics.json's "energy": the run's energy balance (EnergyBalance), joules, in its order; the
/// efficiency null when the pump did no work.
nlohmann::ordered_json EnergyBalanceToJson(const EnergyBalance& e);
/// {"kind": the [controller] kind, then each of ControllerGains}: what ran, reusable as a file's
/// [controller] table.
nlohmann::ordered_json ControllerToJson(const ControllerOptions& c);

/// The firmware's quantization report: per gain its key, unit, field, requested, stored (the
/// integer), quantized (what it stands for, null when infinite) and relative_error.
nlohmann::ordered_json FirmwareGainsToJson(const FirmwareGains& g);

/// The emulated processor's cost: {"mcu", "clock_hz", "samples", "cycles_per_sample_min",
/// "cycles_per_sample_max", "cycles_per_sample_mean", "cycles_per_sample_period" (f_cpu T_s),
/// "cpu_load_max" (max / (f_cpu T_s)), "cpu_load_mean", "latency_cycles_max"}.
nlohmann::ordered_json ProcessorLoadToJson(const ProcessorLoad& p);

}  // namespace hydroservo
