#pragma once
// The firmware's quantization report as text: for the simulate summary, the warnings on stderr
// and the comment of the header `hydroservo firmware` writes.

#include <optional>
#include <string>
#include <vector>

#include "control/firmware_gains.h"
#include "simulation/scenario.h"

namespace hydroservo {

/// The sampled law the firmware runs for this controller (pd_microcontroller as the PID with
/// Ki = 0), firmware = true or not; nullopt for another kind.
std::optional<MicrocontrollerLawOptions> FirmwareLaw(const ControllerOptions& c);

/// The gains without the report rows of keys the controller's kind does not have: a
/// pd_microcontroller runs the firmware's PID with Ki = 0 but has no ki_v_per_m_s key.
FirmwareGains OnlyKindKeys(const ControllerOptions& c, FirmwareGains g);

/// A header line and one line per gain (key and unit, requested, field = stored integer, what it
/// stands for, relative error, "(!)" when lossy), each line starting with `indent`.
std::string FirmwareReportTable(const FirmwareGains& g, const std::string& indent);

/// One sentence per lossy gain: stored as 0, or what it stands for and its error.
std::vector<std::string> FirmwareWarnings(const FirmwareGains& g);

}  // namespace hydroservo
