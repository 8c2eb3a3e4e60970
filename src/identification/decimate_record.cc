#include "identification/decimate_record.h"

#include <algorithm>
#include <cmath>

namespace hydroservo {

std::size_t FitDecimation(const std::vector<IoRecord>& records, std::size_t samples_at_most) {
  std::size_t samples = 0;
  for (const IoRecord& r : records) {
    if (r.t_s.size() < 2 || !IsUniform(r)) return 1;
    samples += r.t_s.size();
  }
  if (samples <= samples_at_most) return 1;
  const std::size_t factor = (samples + samples_at_most - 1) / samples_at_most;
  const double step_s = records.front().t_s[1] - records.front().t_s[0];
  for (const IoRecord& r : records)
    if (std::abs((r.t_s[1] - r.t_s[0]) - step_s) > 1e-6 * step_s ||
        r.t_s.size() / factor < kLeastDecimatedSamples)
      return 1;
  return factor;
}

IoRecord DecimateRecord(const IoRecord& r, std::size_t factor) {
  IoRecord out;
  out.name = r.name;
  const std::size_t n = r.t_s.size(), kept = (n + factor - 1) / factor, half = factor / 2;
  out.t_s.reserve(kept);
  out.u.reserve(kept);
  out.y.reserve(kept);
  for (std::size_t k = 0; k < kept; ++k) {
    const std::size_t at = k * factor, end = std::min(n, at + factor);
    double u = 0.0;
    for (std::size_t i = at; i < end; ++i) u += r.u[i];
    const std::size_t h = std::min({half, at, n - 1 - at});
    double y = 0.0;
    for (std::size_t i = at - h; i <= at + h; ++i) y += r.y[i];
    out.t_s.push_back(r.t_s[at]);
    out.u.push_back(u / static_cast<double>(end - at));
    out.y.push_back(y / static_cast<double>(2 * h + 1));
  }
  return out;
}

double DecimatedBandTopRadS(const IoRecord& decimated) {
  if (decimated.t_s.size() < 2) return 0.0;
  return 0.2 * M_PI / (decimated.t_s[1] - decimated.t_s[0]);
}

}  // namespace hydroservo
