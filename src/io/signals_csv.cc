#include "io/signals_csv.h"

#include <cmath>
#include <iterator>

#include <fmt/format.h>

namespace hydroservo {
namespace {

void Put(std::string& out, double v, char end) {
  if (std::isnan(v)) {
    out += "NaN";
  } else {
    fmt::format_to(std::back_inserter(out), "{}", v);
  }
  out += end;
}

}  // namespace

std::string SignalsToCsv(const SignalLog& signals) {
  std::string out =
      "t_s,reference_m,position_m,velocity_m_s,load_pressure_pa,spool_position_m,"
      "spool_velocity_m_s,command_v,load_flow_m3_s\n";
  out.reserve(out.size() + signals.size() * 180);
  for (const SignalRow& r : signals) {
    Put(out, r.t_s, ',');
    Put(out, r.reference_m, ',');
    Put(out, r.position_m, ',');
    Put(out, r.velocity_m_s, ',');
    Put(out, r.load_pressure_pa, ',');
    Put(out, r.spool_position_m, ',');
    Put(out, r.spool_velocity_m_s, ',');
    Put(out, r.command_v, ',');
    Put(out, r.load_flow_m3_s, '\n');
  }
  return out;
}

}  // namespace hydroservo
