#include "cli/format.h"

#include <cmath>

#include <fmt/format.h>

namespace hydroservo::cli {

std::string FormatRoots(const std::vector<std::complex<double>>& roots) {
  if (roots.empty()) return "none";
  std::string out;
  for (const auto& r : roots) {
    if (!out.empty()) out += ", ";
    out += r.imag() == 0.0 ? fmt::format("{:.6g}", r.real())
                           : fmt::format("{:.6g} {} {:.6g}j", r.real(), r.imag() < 0 ? "-" : "+",
                                         std::abs(r.imag()));
  }
  return out;
}

}  // namespace hydroservo::cli
