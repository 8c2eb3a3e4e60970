#pragma once
// The paper plant's signals as rows, for tests that walk a run sample by sample.

#include <vector>

#include "simulation/signal_log.h"

namespace hydroservo {

struct SignalRow {
  double t_s, reference_m, position_m, velocity_m_s, load_pressure_pa, spool_position_m,
      spool_velocity_m_s, command_v, load_flow_m3_s;
};

inline std::vector<SignalRow> Rows(const SignalLog& log) {
  const auto c = [&](const char* name) { return log.Column(name); };
  const auto t = c("t_s"), r = c("reference_m"), x = c("position_m"), v = c("velocity_m_s"),
             p = c("load_pressure_pa"), xv = c("spool_position_m"), vv = c("spool_velocity_m_s"),
             u = c("command_v"), q = c("load_flow_m3_s");
  std::vector<SignalRow> rows;
  for (std::size_t i = 0; i < log.size(); ++i)
    rows.push_back({t[i], r[i], x[i], v[i], p[i], xv[i], vv[i], u[i], q[i]});
  return rows;
}

}  // namespace hydroservo
