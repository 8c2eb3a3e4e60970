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

std::vector<double> ParseRange(const std::string& option, const std::string& text) {
  if (text.find(':') == std::string::npos) return ParseNumbers(option, text);
  std::string spaced = text;
  for (char& c : spaced)
    if (c == ':') c = ' ';
  const std::vector<double> v = ParseNumbers(option, spaced);
  if (v.size() != 3 || !(v[1] > 0.0) || !(v[2] >= v[0]) || (v[2] - v[0]) / v[1] > 1e5)
    throw std::invalid_argument(fmt::format(
        "{}: \"{}\" must be START:STEP:STOP with STEP > 0 and STOP >= START", option, text));
  std::vector<double> out;
  const long n = static_cast<long>(std::floor((v[2] - v[0]) / v[1] + 1e-9));
  for (long i = 0; i <= n; ++i) out.push_back(v[0] + static_cast<double>(i) * v[1]);
  return out;
}

}  // namespace hydroservo::cli
