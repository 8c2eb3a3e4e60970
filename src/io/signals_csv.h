#pragma once

#include <string>

#include "simulation/signal_log.h"

namespace hydroservo {

/// The signals as CSV: a header of named, unit-suffixed columns, one row per output time, numbers
/// in their shortest exact form (so the same run gives the same bytes), NaN where a signal does
/// not apply (the reference in open loop).
std::string SignalsToCsv(const SignalLog& signals);

}  // namespace hydroservo
