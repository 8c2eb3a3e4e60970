#pragma once
// Text formatting shared by the subcommands.

#include <complex>
#include <string>
#include <vector>

namespace hydroservo::cli {

/// "-9.97, -102.75 + 311.43j, -102.75 - 311.43j", or "none".
std::string FormatRoots(const std::vector<std::complex<double>>& roots);

}  // namespace hydroservo::cli
