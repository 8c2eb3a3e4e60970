#pragma once
// Progress of long work on one line of stderr, rewritten in place ("\r", erase to the end of the
// line) and cleared when the work ends: only on a terminal, never in a CI log or a pipe, and
// never with --quiet. It draws nothing for work that ends within the first half second and at
// most a few times a second after that, so it costs a clock read per call. Asked for with
// --progress[=SECONDS], it prints a whole line every SECONDS instead, whatever stderr is: a batch
// job's log, a pipe to a file, shows how far a long run has come.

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

/// "435 runs/s", "2.5 runs/s": a rate as people read it (whole numbers from 100 up).
std::string PerSecond(double count, double seconds, std::string_view unit);

/// The seconds between two lines of --progress when it is given without a value.
inline constexpr int kDefaultProgressEveryS = 10;

/// --progress[=SECONDS] (1 to 3600; kDefaultProgressEveryS alone) on a subcommand that has
/// AddQuietFlag's --quiet, which it excludes: `every_s` stays 0 when not given.
void AddProgressOption(CLI::App& command, int& every_s);

struct ProgressTiming {
  std::chrono::milliseconds first_draw{500};  ///< nothing drawn before: short work stays silent
  std::chrono::milliseconds min_interval{100};
};

/// "LABEL: DETAIL (P %), E s, about R s left", or "LABEL: STAGE, E s". Count and Fraction may
/// come from several threads; Stage and Clear from the one that owns the line.
class ProgressLine {
  using Clock = std::chrono::steady_clock;

 public:
  /// `out` null: silent, each call returns at once.
  ProgressLine(std::string label, std::FILE* out, ProgressTiming timing = {});
  /// On stderr when ProgressWanted(quiet), else silent.
  ProgressLine(std::string label, bool quiet);
  /// every_s > 0 (--progress): a line of its own on stderr every every_s seconds, the first after
  /// every_s, terminal or not, never erased. 0: as ProgressLine(label, quiet).
  ProgressLine(std::string label, bool quiet, int every_s);
  /// `lines`: each draw a line of its own ending in "\n", at most every timing.min_interval, and
  /// nothing erased (a log's lines); else rewritten in place.
  ProgressLine(std::string label, std::FILE* out, ProgressTiming timing, bool lines);
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;
  ~ProgressLine();

  bool enabled() const { return out_ != nullptr; }
  /// Whether a Count or Fraction now would draw: a caller with a costly detail text asks first.
  bool DrawDue();
  /// Wall time since the line was made: a caller's rate ("rows/s") in its detail text.
  double elapsed_s() const;

  /// DONE of TOTAL UNIT ("312/1000 runs"), with the share done, after a second the rate ("26
  /// runs/s"), and an estimate of the time left.
  void Count(long done, long total, std::string_view unit);
  /// A share in [0, 1] with its own text ("t = 1.2 of 5 s") and, when not empty, a rate after
  /// the share ("(24 %), 4000 rows/s, ...").
  void Fraction(double done, std::string_view detail, std::string_view rate = {});
  /// --progress's last line, drawn whatever the interval (a log shows the work finished, its
  /// rate and its time, however short the work was); nothing on a terminal's line, which the
  /// work's end erases.
  void Finish(double done, std::string_view detail, std::string_view rate = {});
  /// Work that reports no count (one long call): the text with the time spent, refreshed every
  /// second until the next call.
  void Stage(std::string_view text);
  /// Erases the line (if anything was drawn); the next call may draw again. Lines stay.
  void Clear();

 private:
  bool DueLocked(std::chrono::steady_clock::time_point now) const;
  void Draw(const std::string& text);  // with mutex_ held
  // The share's line, with mutex_ held: "DETAIL (P %), RATE, E s, about R s left".
  void DrawFraction(Clock::time_point now, double done, std::string_view detail,
                    std::string_view rate);
  void StopTicker();

  std::string label_;
  std::FILE* out_;
  ProgressTiming timing_;
  bool lines_ = false;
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
