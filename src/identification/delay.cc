#include "identification/delay.h"

#include <algorithm>
#include <optional>

#include "identification/srivc.h"

namespace hydroservo {

IoRecord DelayInput(IoRecord r, int samples) {
  if (samples <= 0 || r.u.empty()) return r;
  const auto d = std::min(static_cast<std::size_t>(samples), r.u.size());
  std::rotate(r.u.rbegin(), r.u.rbegin() + static_cast<std::ptrdiff_t>(d), r.u.rend());
  std::fill(r.u.begin(), r.u.begin() + static_cast<std::ptrdiff_t>(d), r.u[d]);
  return r;
}

int EstimateDelaySamples(const std::vector<IoRecord>& records, const ModelStructure& m,
                         int max_samples) {
  // One corner for every candidate (the undelayed fit's): the delay search costs one SRIVC run
  // per candidate rather than one per corner and candidate.
  const double corner_rad_s = BestTimeDomainFit(records, m).corner_rad_s;
  int best = 0;
  std::optional<double> best_cost;
  for (int d = 0; d <= max_samples; ++d) {
    std::vector<IoRecord> delayed;
    for (const IoRecord& r : records) delayed.push_back(DelayInput(r, d));
    const std::optional<TimeDomainFit> f = FitTimeDomainFrom(delayed, m, corner_rad_s);
    if (f && (!best_cost || f->cost < *best_cost)) best = d, best_cost = f->cost;
  }
  return best;
}

}  // namespace hydroservo
