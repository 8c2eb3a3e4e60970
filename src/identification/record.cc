#include "identification/record.h"

#include <cmath>

namespace hydroservo {

IoRecord RecordFromSignals(const std::string& name, const SignalLog& signals) {
  IoRecord r{name, {}, {}, {}};
  const auto t = signals.Column("t_s"), u = signals.Column("command_v"),
             y = signals.Column("position_m");
  r.t_s.assign(t.begin(), t.end());
  r.u.assign(u.begin(), u.end());
  r.y.assign(y.begin(), y.end());
  return r;
}

bool IsUniform(const IoRecord& r) {
  if (r.t_s.size() < 3) return true;
  const double dt = (r.t_s.back() - r.t_s.front()) / static_cast<double>(r.t_s.size() - 1);
  for (std::size_t i = 1; i < r.t_s.size(); ++i)
    if (std::abs(r.t_s[i] - r.t_s[i - 1] - dt) > 1e-6 * dt) return false;
  return true;
}

}  // namespace hydroservo
