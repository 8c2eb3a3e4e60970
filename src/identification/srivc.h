#pragma once
// Continuous-time transfer functions from records with any input (steps, ramps, operational data,
// a closed loop's reference to its output): the simplified refined instrumental variable method,
// SRIVC (Young and Jakeman 1980; Garnier, Wang and Young 2008, the core of MATLAB's tfest on time
// data and of the CONTSID toolbox).

#include <functional>
#include <optional>
#include <vector>

#include "identification/record.h"
#include "identification/tf_fit.h"

namespace hydroservo {

/// The SRIVC estimate of structure m, jointly over the records, each with its own start: a
/// constant input offset and initial conditions (a position offset among them) estimated with
/// the model, as the output-error fit estimates them. Each iteration filters u and y by 1/A(s)
/// of the current model (state-variable filter), fits B and A by instrumental variables whose
/// instruments come from the current model's output simulated from its estimated start (free of
/// the output's noise), and repeats to convergence. A known integrator stays at s = 0 (the filter
/// uses a stable pole in its place). Started from the filter (s + w_c)^n for w_c across the
/// records' band; the estimate that simulates the records best (each from its estimated start) is
/// kept.
/// `poll`, when given, runs before each start and may throw to stop the fit.
/// @throws std::invalid_argument when the records are not uniformly sampled with one step, are
///         shorter than the parameters need, or no start gives a model; what `poll` throws.
TransferFunction FitTimeDomain(const std::vector<IoRecord>& records, const ModelStructure& m,
                               const std::function<void()>& poll = {});

/// The SRIVC estimate from one filter corner w_c (rad/s), and its SimulationCost (each record
/// from its estimated start); nullopt when it gives no model.
struct TimeDomainFit {
  TransferFunction model;
  double corner_rad_s;
  double cost;
};
std::optional<TimeDomainFit> FitTimeDomainFrom(const std::vector<IoRecord>& records,
                                               const ModelStructure& m, double corner_rad_s);

/// The best corner's fit, as FitTimeDomain chooses it.
/// @throws as FitTimeDomain.
TimeDomainFit BestTimeDomainFit(const std::vector<IoRecord>& records, const ModelStructure& m,
                                const std::function<void()>& poll = {});

}  // namespace hydroservo
