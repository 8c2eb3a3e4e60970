#pragma once
// The identification pipeline: frequency response at the excited lines of each record, a
// frequency-domain fit to start from, and the output-error fit on the time data.

#include <vector>

#include "identification/frf_estimate.h"
#include "identification/record.h"
#include "identification/tf_fit.h"

namespace hydroservo {

struct IdentifyOptions {
  ModelStructure structure;
  /// Transient left out of the frequency estimates; negative: a fifth of each record, at most 2 s.
  double skip_s = -1.0;
};

struct IdentifyResult {
  TransferFunction frequency_fit{Polynomial({0.0}), Polynomial({1.0})};  ///< Levy + SK
  TransferFunction model{Polynomial({0.0}), Polynomial({1.0})};          ///< output error
  std::vector<FrfPoint> frf;        ///< every record's lines, by frequency
  std::vector<double> fit_percent;  ///< per estimation record, of `model`
  int output_error_iterations = 0;
};

/// @throws std::invalid_argument when the records excite too few frequencies for the structure.
IdentifyResult Identify(const std::vector<IoRecord>& records, const IdentifyOptions& o);

double SkipFor(const IoRecord& r, double skip_s);

}  // namespace hydroservo
