#pragma once
// A choice of model order by Akaike's criterion: one fit per denominator order of a range, the
// lowest AIC recommended. What the CLI's --order LOW:HIGH and Python's order=(low, high) share.

#include <cstddef>
#include <functional>
#include <optional>
#include <vector>

#include "identification/identify.h"

namespace hydroservo {

/// One structure of the range, fitted.
struct OrderCandidate {
  ModelStructure structure;
  double fit_percent = 0.0;                      ///< mean over the estimation records
  std::optional<double> validation_fit_percent;  ///< on the validation record, when given
  double aic = 0.0;                              ///< IdentifyResult::aic
};

struct OrderSelection {
  std::vector<OrderCandidate> candidates;  ///< from the lowest order up
  std::size_t recommended = 0;  ///< the candidate with the lowest AIC (the first on a tie)
  IdentifyResult result;        ///< the recommended candidate's fit in full
  /// The options it was fitted with: its structure, and delay_s set to the fit's (for ValidateOn).
  IdentifyOptions options;
};

/// Called before each order's fit: the order, its index in the range (from 0) and the range's
/// size.
using OrderProgress = std::function<void(int order, int index, int count)>;

/// Identify() for each denominator order from low_order to high_order, each with o's zeros (at
/// most order - 1) and integrator, and, when `validation` is given, each fit's fit % on it.
/// @throws std::invalid_argument as Identify does, and when the range is not 1 <= low_order <=
///         high_order <= kMaxDenominatorOrder (each front end checks it first in its own names).
OrderSelection SelectOrderByAic(const std::vector<IoRecord>& records,
                                const std::optional<IoRecord>& validation, const IdentifyOptions& o,
                                int low_order, int high_order, const OrderProgress& progress = {});

}  // namespace hydroservo
