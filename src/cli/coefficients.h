#pragma once
// Command-line parsing of coefficient lists and ranges. Every range of values on the command line
// is LO:HI:N, N values from LO to HI with both ends included (as MATLAB's linspace and logspace
// take them), or a list; the option's name or help says the unit.

#include <string>
#include <utility>
#include <vector>

namespace hydroservo::cli {

/// "1 205.5 10560 0" or "1,205.5,10560,0" -> {1, 205.5, 10560, 0}.
/// @throws std::invalid_argument naming the option and the bad entry.
std::vector<double> ParseNumbers(const std::string& option, const std::string& text);

/// "1:0.5:6" (start:step:stop, stop included) or a list "1,2,4": the old form of experiment's
/// --freqs, kept for it alone (StartStepStopAsGrid says what to write instead).
/// @throws std::invalid_argument naming the option and what is allowed.
std::vector<double> ParseRange(const std::string& option, const std::string& text);

/// The LO:HI:N that gives the same values as a START:STEP:STOP ("1:0.5:6" -> "1:6:11"), or the
/// text itself when it is a list.
std::string StartStepStopAsGrid(const std::string& text);

/// The most values a grid or a shard count may have.
inline constexpr long kMaxGridCount = 1'000'000;

enum class Spacing {
  kLinear,       ///< equal steps (linspace)
  kLogarithmic,  ///< equal ratios, 0 < LO < HI (logspace): frequencies
};

/// "LO:HI:N" (N values, both ends included, 2 <= N <= kMaxGridCount) or a list. Each value is
/// the nearest to its 15-digit decimal, so that 0.1:0.3:3 gives 0.2, not 0.19999999999999998.
/// @throws std::invalid_argument naming the option and what is allowed.
std::vector<double> ParseGrid(const std::string& option, const std::string& text,
                              Spacing spacing = Spacing::kLinear);

/// "K/N" with whole numbers 1 <= K <= N <= kMaxGridCount, nothing else.
/// @throws std::invalid_argument naming the option and what is allowed.
std::pair<int, int> ParseShard(const std::string& option, const std::string& text);

}  // namespace hydroservo::cli
