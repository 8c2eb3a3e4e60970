#pragma once
// The piston's contacts with its end stops, as the output instants show them: a run that hits a
// stop has a result that depends on the stop's made-up stiffness, and the user should know it.

#include <string>
#include <vector>

#include "simulation/signal_log.h"

namespace hydroservo {

struct EndStopContact {
  double start_s;            ///< the first output instant beyond the stop
  double end_s;              ///< the last one (the run's end when it stays there)
  int side;                  ///< +1 the outer stop (+half_stroke_m), -1 the inner one
  double impact_speed_m_s;   ///< |velocity| at the instant before the contact, toward the stop
  double max_penetration_m;  ///< the deepest |x| - half_stroke_m of the contact
};

/// Each stretch of output instants with |position_m| > half_stroke_m. A contact shorter than the
/// output step may fall between two instants and go unseen.
/// @pre the signals have t_s, position_m and velocity_m_s.
std::vector<EndStopContact> EndStopContacts(const SignalLog& signals, double half_stroke_m);

/// "2 end-stop contact(s): at 0.4120 s on the outer stop, coming in at 0.31 m/s, 0.4 mm deep; ..."
/// (the first three, and how many more).
std::string DescribeEndStopContacts(const std::vector<EndStopContact>& contacts);

}  // namespace hydroservo
