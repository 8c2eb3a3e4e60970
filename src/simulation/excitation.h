#pragma once
// Excitation signals for identification experiments.

#include <vector>

#include "simulation/reference.h"

namespace hydroservo {

/// Cosines at the given frequencies with Schroeder's phases (phi_k = -pi k (k - 1) / K), which
/// keep the crest factor low, scaled so the sum peaks at peak_amplitude over one common period.
MultisineShape SchroederMultisine(const std::vector<double>& frequencies_hz, double peak_amplitude);

}  // namespace hydroservo
