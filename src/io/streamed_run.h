#pragma once
// A run whose signals.csv is written to disk as the run makes its rows, so that memory does not
// grow with them: the CLI's way to run a scenario (the library's Simulate holds the whole log).

#include <string>
#include <vector>

#include "io/atomic_file.h"
#include "simulation/scenario.h"
#include "simulation/simulator.h"

namespace hydroservo {

/// Runs `s` as Simulate does, writing signals.csv's header and rows into `signals_csv` (the
/// caller's temporary, committed with the run's other files or removed when the run fails) in the
/// bytes SignalsToCsv gives the whole log. The result's signals hold only the columns the
/// metrics read (KeptSignals) and those in `also_keep`, one row per row written;
/// `options.signal_sink` is replaced.
/// @throws what Simulate throws, and std::runtime_error when the file cannot be written.
SimulationResult SimulateStreamed(const Scenario& s, AtomicFile& signals_csv,
                                  SimulateOptions options = {},
                                  std::vector<std::string> also_keep = {});

}  // namespace hydroservo
