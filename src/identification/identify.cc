#include "identification/identify.h"

#include <algorithm>

namespace hydroservo {

double SkipFor(const IoRecord& r, double skip_s) {
  if (skip_s >= 0.0) return r.t_s.front() + skip_s;
  return r.t_s.front() + std::min(2.0, 0.2 * (r.t_s.back() - r.t_s.front()));
}

IdentifyResult Identify(const std::vector<IoRecord>& records, const IdentifyOptions& o) {
  o.structure.Validate();
  IdentifyResult result;
  for (const IoRecord& r : records)
    for (const FrfPoint& p : EstimateFrf(r, SkipFor(r, o.skip_s))) result.frf.push_back(p);
  std::sort(result.frf.begin(), result.frf.end(), [](const FrfPoint& a, const FrfPoint& b) {
    return a.frequency_rad_s < b.frequency_rad_s;
  });
  result.frequency_fit = FitFrequencyResponse(result.frf, o.structure);
  const OutputErrorResult oe = FitOutputError(records, result.frequency_fit, o.structure);
  result.model = oe.model;
  result.output_error_iterations = oe.iterations;
  for (const IoRecord& r : records)
    result.fit_percent.push_back(FitPercent(r.y, SimulateRecord(result.model, r)));
  return result;
}

}  // namespace hydroservo
