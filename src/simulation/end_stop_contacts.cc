#include "simulation/end_stop_contacts.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "model/signal_names.h"

namespace hydroservo {

std::vector<EndStopContact> EndStopContacts(const SignalLog& signals, double half_stroke_m) {
  const auto t = signals.Column(signal_name::kTimeS);
  const auto x = signals.Column(signal_name::kPositionM);
  const auto v = signals.Column(signal_name::kVelocityMS);
  std::vector<EndStopContact> contacts;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double over_m = std::abs(x[i]) - half_stroke_m;
    if (!(over_m > 0.0)) continue;
    const int side = x[i] > 0.0 ? 1 : -1;
    if (!contacts.empty() && contacts.back().end_s == t[i - 1] && contacts.back().side == side) {
      contacts.back().end_s = t[i];
      contacts.back().max_penetration_m = std::max(contacts.back().max_penetration_m, over_m);
      continue;
    }
    // The speed the piston came in with: the instant before, or this one at the run's start.
    const double speed_m_s = std::max(0.0, side * v[i > 0 ? i - 1 : 0]);
    contacts.push_back({t[i], t[i], side, speed_m_s, over_m});
  }
  return contacts;
}

std::string DescribeEndStopContacts(const std::vector<EndStopContact>& contacts) {
  std::string out = fmt::format("{} end-stop contact(s):", contacts.size());
  for (std::size_t k = 0; k < std::min<std::size_t>(contacts.size(), 3); ++k) {
    const EndStopContact& c = contacts[k];
    out += fmt::format("{} at {:.4f} s on the {} stop, coming in at {:.3g} m/s, {:.3g} mm deep",
                       k == 0 ? "" : ";", c.start_s, c.side > 0 ? "outer" : "inner",
                       c.impact_speed_m_s, c.max_penetration_m * 1e3);
  }
  if (contacts.size() > 3) out += fmt::format("; and {} more", contacts.size() - 3);
  return out;
}

}  // namespace hydroservo
