#pragma once
// Progress of long work on one line of stderr, rewritten in place ("\r", erase to the end of the
// line) and cleared when the work ends: only on a terminal, never in a CI log or a pipe, and
// never with --quiet. It draws nothing for work that ends within the first half second and at
// most a few times a second after that, so it costs a clock read per call.

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <string>
#include <string_view>
#include <thread>

namespace CLI {
class App;
}

namespace hydroservo::cli {

/// True when progress should show: stderr is a terminal whose TERM is not "dumb", and not quiet.
bool ProgressWanted(bool quiet);

/// The same --quiet flag on every subcommand that shows progress.
void AddQuietFlag(CLI::App& command, bool& quiet);

struct ProgressTiming {
  std::chrono::milliseconds first_draw{500};  ///< nothing drawn before: short work stays silent
  std::chrono::milliseconds min_interval{100};
};

/// "LABEL: DETAIL (P %), E s, about R s left", or "LABEL: STAGE, E s". Count and Fraction may
/// come from several threads; Stage and Clear from the one that owns the line.
class ProgressLine {
 public:
  /// `out` null: silent, each call returns at once.
  ProgressLine(std::string label, std::FILE* out, ProgressTiming timing = {});
  /// On stderr when ProgressWanted(quiet), else silent.
  ProgressLine(std::string label, bool quiet);
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;
  ~ProgressLine();

  bool enabled() const { return out_ != nullptr; }
  /// Whether a Count or Fraction now would draw: a caller with a costly detail text asks first.
  bool DrawDue();

  /// DONE of TOTAL UNIT ("312/1000 runs"), with the share done and an estimate of the time left.
  void Count(long done, long total, std::string_view unit);
  /// A share in [0, 1] with its own text ("t = 1.2 of 5 s").
  void Fraction(double done, std::string_view detail);
  /// Work that reports no count (one long call): the text with the time spent, refreshed every
  /// second until the next call.
  void Stage(std::string_view text);
  /// Erases the line (if anything was drawn); the next call may draw again.
  void Clear();

 private:
  bool DueLocked(std::chrono::steady_clock::time_point now) const;
  void Draw(const std::string& text);  // with mutex_ held
  void StopTicker();

  std::string label_;
  std::FILE* out_;
  ProgressTiming timing_;
  std::size_t width_ = 0;  ///< the terminal's columns; 0: no limit
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_{};
  bool drawn_ = false;
  std::mutex mutex_;
  std::condition_variable_any ticker_wake_;
  std::string stage_;
  std::mutex ticker_mutex_;  ///< guards ticker_: Count may stop it from any thread
  std::jthread ticker_;
};

}  // namespace hydroservo::cli
