#pragma once
// Frequency response from time records, as the paper's sine tests measure it (section 2.3): the
// amplitude ratio and phase of output to input at the excitation frequency, by correlation over a
// whole number of periods after the transient, with the output's harmonic distortion.

#include <complex>
#include <vector>

#include "identification/record.h"

namespace hydroservo {

struct FrfPoint {
  double frequency_rad_s;
  std::complex<double> response;  ///< Y / U at that frequency
  /// sqrt(sum over harmonics 2..5 of |Y_h|^2) / |Y_1|, in %: how far the output is from a sine.
  double distortion_percent;
};

/// The frequencies (Hz) of the input's spectral lines after skip_s: local peaks of the DFT with at
/// least `threshold` of the strongest line's amplitude, refined between bins.
std::vector<double> ExcitedFrequencies(const IoRecord& r, double skip_s, double threshold = 0.1);

/// The response at f_hz, correlating input and output with e^{-j w t} over the longest stretch that
/// ends at the record's end, starts after skip_s and spans a whole number of periods.
/// @throws std::invalid_argument when less than one period follows skip_s.
FrfPoint EstimateAt(const IoRecord& r, double f_hz, double skip_s);

/// EstimateAt for each excited frequency.
std::vector<FrfPoint> EstimateFrf(const IoRecord& r, double skip_s);

}  // namespace hydroservo
