#pragma once
// The firmware's quantization report as text: for the simulate summary, the warnings on stderr
// and the comment of the header `hydroservo firmware` writes.

#include <optional>
#include <string>
#include <vector>

#include "control/firmware_gains.h"

namespace hydroservo {

/// A header line and one line per gain (key and unit, requested, field = stored integer, what it
/// stands for, relative error, "(!)" when lossy), each line starting with `indent`.
std::string FirmwareReportTable(const FirmwareGains& g, const std::string& indent);

/// One sentence per lossy gain: stored as 0, or what it stands for and its error.
std::vector<std::string> FirmwareWarnings(const FirmwareGains& g);

}  // namespace hydroservo
