#include "identification/order_selection.h"

#include <algorithm>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>

namespace hydroservo {

OrderSelection SelectOrderByAic(const std::vector<IoRecord>& records,
                                const std::optional<IoRecord>& validation, const IdentifyOptions& o,
                                int low_order, int high_order, const OrderProgress& progress) {
  if (!(1 <= low_order && low_order <= high_order && high_order <= kMaxDenominatorOrder))
    throw std::invalid_argument(
        fmt::format("the order range {}:{} must have 1 <= low <= high <= {}", low_order, high_order,
                    kMaxDenominatorOrder));
  OrderSelection selection;
  for (int n = low_order; n <= high_order; ++n) {
    if (progress) progress(n, n - low_order, high_order - low_order + 1);
    IdentifyOptions trial = o;
    trial.structure.den_order = n;
    trial.structure.num_order = std::min(o.structure.num_order, n - 1);
    trial.structure.Validate();
    IdentifyResult r = Identify(records, trial);
    trial.delay_s = r.delay_s;
    OrderCandidate c{trial.structure, r.mean_fit_percent(), std::nullopt, r.aic(trial.structure)};
    if (validation) c.validation_fit_percent = ValidateOn(r.model, *validation, trial).fit_percent;
    if (selection.candidates.empty() || c.aic < selection.candidates[selection.recommended].aic) {
      selection.recommended = selection.candidates.size();
      selection.result = std::move(r);
      selection.options = trial;
    }
    selection.candidates.push_back(c);
  }
  return selection;
}

}  // namespace hydroservo
