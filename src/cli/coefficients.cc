#include "cli/coefficients.h"

#include <cmath>
#include <cstdlib>
#include <stdexcept>

#include <fmt/format.h>

#include "io/number_text.h"

namespace hydroservo::cli {

std::vector<double> ParseNumbers(const std::string& option, const std::string& text) {
  std::vector<double> values;
  std::string token;
  const auto flush = [&]() {
    if (token.empty()) return;
    double v = 0.0;
    if (!ParseFiniteNumber(token, v)) {
      // Only a polynomial's coefficients have an order to state.
      const bool polynomial = option == "--num" || option == "--den";
      throw std::invalid_argument(
          fmt::format("{}: \"{}\" is not a finite number (write numbers separated by spaces or "
                      "commas{})",
                      option, token, polynomial ? ", highest power first" : ""));
    }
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

namespace {

// The numbers of "A:B:C" (any count of fields).
std::vector<double> ColonFields(const std::string& option, const std::string& text) {
  std::string spaced = text;
  for (char& c : spaced)
    if (c == ':') c = ' ';
  return ParseNumbers(option, spaced);
}

// The double nearest to v's 15-digit decimal: what a person meant by a value computed in steps.
// (strtod, not stod: stod throws for a subnormal.)
double Decimal(double v) { return std::strtod(fmt::format("{:.15g}", v).c_str(), nullptr); }

}  // namespace

std::vector<double> ParseRange(const std::string& option, const std::string& text) {
  if (text.find(':') == std::string::npos) return ParseNumbers(option, text);
  const std::vector<double> v = ColonFields(option, text);
  if (v.size() != 3 || !(v[1] > 0.0) || !(v[2] >= v[0]) || (v[2] - v[0]) / v[1] > 1e5)
    throw std::invalid_argument(fmt::format(
        "{}: \"{}\" must be START:STEP:STOP with STEP > 0 and STOP >= START", option, text));
  std::vector<double> out;
  const long n = static_cast<long>(std::floor((v[2] - v[0]) / v[1] + 1e-9));
  for (long i = 0; i <= n; ++i) out.push_back(Decimal(v[0] + static_cast<double>(i) * v[1]));
  return out;
}

std::string StartStepStopAsGrid(const std::string& text) {
  if (text.find(':') == std::string::npos) return text;
  const std::vector<double> v = ParseRange("START:STEP:STOP", text);
  if (v.size() == 1) return fmt::format("{}", v.front());
  return fmt::format("{}:{}:{}", v.front(), v.back(), v.size());
}

std::vector<double> ParseGrid(const std::string& option, const std::string& text, Spacing spacing) {
  const bool log = spacing == Spacing::kLogarithmic;
  if (text.find(':') == std::string::npos) {
    std::vector<double> list = ParseNumbers(option, text);
    for (double v : list)
      if (log && !(v > 0.0))
        throw std::invalid_argument(
            fmt::format("{} {}: {:g} is not allowed; each value must be > 0", option, text, v));
    return list;
  }
  const std::vector<double> v = ColonFields(option, text);
  const bool ends_ok = !log || (v.size() == 3 && v[0] > 0.0 && v[1] > v[0]);
  if (v.size() != 3 || v[2] < 2 || v[2] != std::floor(v[2]) ||
      v[2] > static_cast<double>(kMaxGridCount) || !ends_ok)
    throw std::invalid_argument(
        fmt::format("{} {}: write LO:HI:N, N values from LO to HI{} with a whole N from 2 to {}",
                    option, text, log ? " in equal ratios, 0 < LO < HI," : "", kMaxGridCount));
  const int n = static_cast<int>(v[2]);
  std::vector<double> out;
  out.reserve(static_cast<std::size_t>(n));
  const double lo = log ? std::log(v[0]) : v[0], hi = log ? std::log(v[1]) : v[1];
  for (int i = 0; i < n; ++i) {
    // lerp: exact at both ends, and no overflow between ends of opposite signs near DBL_MAX.
    const double x = std::lerp(lo, hi, static_cast<double>(i) / (n - 1));
    out.push_back(i == 0 ? v[0] : i == n - 1 ? v[1] : Decimal(log ? std::exp(x) : x));
  }
  return out;
}

std::pair<int, int> ParseShard(const std::string& option, const std::string& text) {
  const auto whole = [](const std::string& part) {
    if (part.empty() || part.size() > 7 ||
        part.find_first_not_of("0123456789") != std::string::npos)
      return 0L;
    return std::stol(part);
  };
  const auto slash = text.find('/');
  const long k = slash == std::string::npos ? 0 : whole(text.substr(0, slash));
  const long n = slash == std::string::npos ? 0 : whole(text.substr(slash + 1));
  if (k < 1 || n < 1 || k > n || n > kMaxGridCount)
    throw std::invalid_argument(
        fmt::format("{} {}: write K/N with whole numbers 1 <= K <= N <= {}, as 2/4", option, text,
                    kMaxGridCount));
  return {static_cast<int>(k), static_cast<int>(n)};
}

}  // namespace hydroservo::cli
