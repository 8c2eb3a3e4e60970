#pragma once
// Command-line parsing of coefficient lists and ranges.

#include <string>
#include <vector>

namespace hydroservo::cli {

/// "1 205.5 10560 0" or "1,205.5,10560,0" -> {1, 205.5, 10560, 0}.
/// @throws std::invalid_argument naming the option and the bad entry.
std::vector<double> ParseNumbers(const std::string& option, const std::string& text);

}  // namespace hydroservo::cli
