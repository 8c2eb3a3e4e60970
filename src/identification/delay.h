#pragma once
// A dead time between the input and the output (a valve's, a controller's sample delay, a
// transport delay): fitted as G(s) e^{-sT} by delaying the input a whole number of samples.

#include <vector>

#include "identification/record.h"
#include "identification/tf_fit.h"

namespace hydroservo {

/// The record with its input moved `samples` later, the first value held before: a record of
/// G e^{-sT} becomes one of G.
IoRecord DelayInput(IoRecord r, int samples);

/// The whole number of samples in [0, max_samples] whose delayed input the time-domain fit
/// (from the filter corner the undelayed records choose) simulates best.
/// @throws std::invalid_argument as the time-domain fit does.
int EstimateDelaySamples(const std::vector<IoRecord>& records, const ModelStructure& m,
                         int max_samples);

}  // namespace hydroservo
