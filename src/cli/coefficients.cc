#include "cli/coefficients.h"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace hydroservo::cli {

std::vector<double> ParseNumbers(const std::string& option, const std::string& text) {
  std::vector<double> values;
  std::string token;
  const auto flush = [&]() {
    if (token.empty()) return;
    std::size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(token, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != token.size() || !std::isfinite(v))
      throw std::invalid_argument(
          fmt::format("{}: \"{}\" is not a finite number (write numbers separated by spaces or "
                      "commas, highest power first)",
                      option, token));
    values.push_back(v);
    token.clear();
  };
  for (char c : text) {
    if (c == ' ' || c == ',' || c == '\t') {
      flush();
    } else {
      token += c;
    }
  }
  flush();
  if (values.empty()) throw std::invalid_argument(fmt::format("{}: no numbers given", option));
  return values;
}

}  // namespace hydroservo::cli
