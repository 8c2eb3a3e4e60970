#pragma once

#include <vector>

namespace hydroservo {

/// One output sample of a run, on the uniform output grid.
struct SignalRow {
  double t_s;
  double reference_m;  ///< NaN in open loop
  double position_m;
  double velocity_m_s;
  double load_pressure_pa;
  double spool_position_m;
  double spool_velocity_m_s;
  double command_v;  ///< the command at the valve (after the DAC and the delay line)
  double load_flow_m3_s;
};

using SignalLog = std::vector<SignalRow>;

}  // namespace hydroservo
