#pragma once
// Frequency response from time records, as the paper's sine tests measure it (section 2.3): the
// amplitude ratio and phase of output to input at the excitation frequency, by correlation over a
// whole number of periods after the transient; and how far the output is from a linear response.

#include <complex>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "identification/record.h"

namespace hydroservo {

struct FrfPoint {
  double frequency_rad_s;
  std::complex<double> response;  ///< Y / U at that frequency
  /// The distortion of the record the point came from (Linearity); NaN where it is not defined.
  double distortion_percent;
};

/// The frequencies (Hz) of the input's spectral lines after skip_s: local peaks of the DFT with at
/// least `threshold` of the strongest line's amplitude, placed between bins by a parabola and then,
/// when there are at most `refine_at_most` of them, refined (each refinement correlates the
/// whole record some 40 times: a broadband record's thousands of peaks made that quadratic in its
/// length).
std::vector<double> ExcitedFrequencies(const IoRecord& r, double skip_s, double threshold = 0.1,
                                       std::size_t refine_at_most = SIZE_MAX);

/// The highest frequency a record resolves: half its sample rate, by its longest step.
double NyquistHz(const IoRecord& r);

/// The response at f_hz, correlating input and output with e^{-j w t} over the longest stretch that
/// ends at the record's end, starts after skip_s and spans a whole number of periods. With two or
/// more periods, the output's drift (the slope between the means of the first and the last
/// period: an integrating plant's answer to a command offset) is taken out first.
/// @throws std::invalid_argument when less than one period follows skip_s, or f_hz is not below
///         the record's Nyquist frequency.
FrfPoint EstimateAt(const IoRecord& r, double f_hz, double skip_s);

/// EstimateAt's checks alone (cheap: no correlation), for a caller that needs only to know
/// whether it would refuse, and with which message; `nyquist_hz` is NyquistHz(r), found once for
/// all of a record's lines.
/// @throws as EstimateAt.
void CheckEstimable(const IoRecord& r, double f_hz, double skip_s, double nyquist_hz);

/// How far a record's output is from the response of a linear system, as the best-linear-
/// approximation method measures it (Pintelon & Schoukens, System Identification, ch. 3): over
/// the whole periods of a periodic excitation after skip_s, the output's drift taken out, the
/// DFT lines k f0 of the period. A linear system answers only at the excited lines; the output
/// at the other lines (up to 5 times the highest excited one, below Nyquist) is distortion, and
/// the scatter of the excited lines from period to period is noise.
struct Linearity {
  bool defined = false;
  std::string why_undefined;  ///< e.g. "the input is not periodic over the record (a step, a log or
                              ///< a chirp)"
  double period_s = 0.0;
  int periods = 0;
  /// sqrt(output power at the non-excited lines / at the excited lines), in %.
  double distortion_percent = 0.0;
  /// sqrt(variance of the excited lines' mean over the periods / their power), in %; NaN with
  /// a single period.
  double noise_percent = 0.0;
};

/// Linearity of r at the lines `excited_hz` (ExcitedFrequencies), after skip_s.
Linearity AnalyzeLinearity(const IoRecord& r, const std::vector<double>& excited_hz, double skip_s);

}  // namespace hydroservo
