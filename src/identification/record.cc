#include "identification/record.h"

#include <cmath>

namespace hydroservo {

bool IsUniform(const IoRecord& r) {
  if (r.t_s.size() < 3) return true;
  const double dt = (r.t_s.back() - r.t_s.front()) / static_cast<double>(r.t_s.size() - 1);
  for (std::size_t i = 1; i < r.t_s.size(); ++i)
    if (std::abs(r.t_s[i] - r.t_s[i - 1] - dt) > 1e-6 * dt) return false;
  return true;
}

}  // namespace hydroservo
