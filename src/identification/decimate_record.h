#pragma once
// Long records sampled far above the band a model needs, thinned for the fit: a record of 1e7
// samples at 1 kHz holds a 4 Hz plant's response a hundred times over, and every pass of the
// fits over it costs its length.

#include <cstddef>
#include <vector>

#include "identification/record.h"

namespace hydroservo {

/// How many records' samples the fits take at most before they are decimated (FitDecimation).
inline constexpr std::size_t kFitSamplesAtMost = 1'000'000;

/// A decimated record keeps at least this many samples, or none is decimated.
inline constexpr std::size_t kLeastDecimatedSamples = 100;

/// The factor that brings the records' samples to at most `samples_at_most` in all: 1 when they
/// have no more, when a record is not uniformly sampled (a hold's mean needs a step), when the
/// records' steps differ (the band check reads one rate), or when a record would keep fewer than
/// kLeastDecimatedSamples (a short record beside a long one).
std::size_t FitDecimation(const std::vector<IoRecord>& records, std::size_t samples_at_most);

/// Every factor-th sample of r, anti-alias filtered as the fits read a record: the input, held
/// between samples, is averaged over each new hold interval (its integral kept, so the held
/// simulation's response stays right to second order in the new step), the output over a centred
/// window of 2 floor(factor / 2) + 1 samples (cut symmetric at the ends), so that neither is
/// shifted in time and the output's noise is averaged rather than aliased.
/// @pre r uniformly sampled, factor >= 1.
IoRecord DecimateRecord(const IoRecord& r, std::size_t factor);

/// The fastest root (rad/s) a decimated record pins down, as the time-domain fit's band ends:
/// a tenth of its sample rate.
double DecimatedBandTopRadS(const IoRecord& decimated);

}  // namespace hydroservo
