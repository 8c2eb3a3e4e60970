#pragma once
// A simulation's signals as an identification record: the step between the simulator and the
// fits, so that identification needs no simulator.

#include <string>

#include "identification/record.h"
#include "simulation/signal_log.h"

namespace hydroservo {

/// The command (input) and position (output) of a simulation's signals, the columns
/// RecordColumns names by default (t_s, command_v, position_m), as ReadRecord reads them from the
/// signals.csv the run writes.
/// @throws std::out_of_range naming a column the log does not hold.
IoRecord RecordFromSignals(const std::string& name, const SignalLog& signals);

}  // namespace hydroservo
