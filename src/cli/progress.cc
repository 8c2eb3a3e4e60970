#include "cli/progress.h"

#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

namespace hydroservo::cli {
namespace {

using Clock = std::chrono::steady_clock;
bool IsTerminal(std::FILE* f) { return f != nullptr && isatty(fileno(f)) == 1; }

std::size_t Columns(std::FILE* f) {
  winsize w{};
  if (!IsTerminal(f) || ioctl(fileno(f), TIOCGWINSZ, &w) != 0 || w.ws_col == 0) return 0;
  return w.ws_col;
}

// "7 s", "2 min 05 s", "1 h 02 min".
std::string Duration(double s) {
  const long whole = std::lround(std::max(0.0, s));
  if (whole < 60) return fmt::format("{} s", whole);
  if (whole < 3600) return fmt::format("{} min {:02} s", whole / 60, whole % 60);
  return fmt::format("{} h {:02} min", whole / 3600, whole % 3600 / 60);
}

}  // namespace

bool ProgressWanted(bool quiet) {
  if (quiet || !IsTerminal(stderr)) return false;
  const char* term = std::getenv("TERM");
  return term == nullptr || std::strcmp(term, "dumb") != 0;
}

void AddQuietFlag(CLI::App& command, bool& quiet) {
  command.add_flag("-q,--quiet", quiet,
                   "no progress line on the terminal (it never shows when stderr is not one)");
}

std::string PerSecond(double count, double seconds, std::string_view unit) {
  const double rate = count / std::max(seconds, 1e-3);
  return rate >= 100.0 ? fmt::format("{:.0f} {}/s", rate, unit)
                       : fmt::format("{:.3g} {}/s", rate, unit);
}

void AddProgressOption(CLI::App& command, int& every_s) {
  CLI::Option* progress =
      command
          .add_flag(fmt::format("--progress{{{}}}", kDefaultProgressEveryS), every_s,
                    fmt::format("print a progress line (time or runs done, rate, time left) every "
                                "SECONDS of wall time ({} when given alone) on stderr, also when "
                                "it is a file or a pipe: --progress=60",
                                kDefaultProgressEveryS))
          ->check(CLI::Range(1, 3600));
  if (CLI::Option* quiet = command.get_option_no_throw("--quiet")) progress->excludes(quiet);
}

ProgressLine::ProgressLine(std::string label, std::FILE* out, ProgressTiming timing)
    : ProgressLine(std::move(label), out, timing, false) {}

ProgressLine::ProgressLine(std::string label, std::FILE* out, ProgressTiming timing, bool lines)
    : label_(std::move(label)),
      out_(out),
      timing_(timing),
      lines_(lines),
      width_(lines ? 0 : Columns(out)),
      start_(Clock::now()) {}

ProgressLine::ProgressLine(std::string label, bool quiet)
    : ProgressLine(std::move(label), ProgressWanted(quiet) ? stderr : nullptr) {}

ProgressLine::ProgressLine(std::string label, bool quiet, int every_s)
    : ProgressLine(
          std::move(label), every_s > 0 || ProgressWanted(quiet) ? stderr : nullptr,
          every_s > 0 ? ProgressTiming{std::chrono::seconds(every_s), std::chrono::seconds(every_s)}
                      : ProgressTiming{},
          every_s > 0) {}

ProgressLine::~ProgressLine() { Clear(); }

bool ProgressLine::DrawDue() {
  if (out_ == nullptr) return false;
  std::lock_guard lock(mutex_);
  return DueLocked(Clock::now());
}

double ProgressLine::elapsed_s() const {
  return std::chrono::duration<double>(Clock::now() - start_).count();
}

bool ProgressLine::DueLocked(Clock::time_point now) const {
  return now - start_ >= timing_.first_draw &&
         (!drawn_ || now - last_draw_ >= timing_.min_interval);
}

void ProgressLine::Draw(const std::string& text) {
  std::string line = label_ + ": " + text;
  // A line longer than the terminal wraps, and "\r" would then rewrite only its last row.
  if (width_ > 1 && line.size() >= width_) line.resize(width_ - 1);
  std::fputs((lines_ ? line + "\n" : "\r" + line + "\x1b[K").c_str(), out_);
  std::fflush(out_);
  drawn_ = true;
  last_draw_ = Clock::now();
}

void ProgressLine::Count(long done, long total, std::string_view unit) {
  if (!DrawDue()) return;
  const double share = total > 0 ? static_cast<double>(done) / static_cast<double>(total) : 0.0;
  const double elapsed = elapsed_s();
  Fraction(share, fmt::format("{}/{} {}", done, total, unit),
           elapsed >= 1.0 ? PerSecond(static_cast<double>(done), elapsed, unit) : "");
}

void ProgressLine::Fraction(double done, std::string_view detail, std::string_view rate) {
  if (out_ == nullptr) return;
  StopTicker();
  const Clock::time_point now = Clock::now();
  std::lock_guard lock(mutex_);
  if (DueLocked(now)) DrawFraction(now, done, detail, rate);
}

void ProgressLine::Finish(double done, std::string_view detail, std::string_view rate) {
  if (out_ == nullptr || !lines_) return;
  StopTicker();
  std::lock_guard lock(mutex_);
  DrawFraction(Clock::now(), done, detail, rate);
}

void ProgressLine::DrawFraction(Clock::time_point now, double done, std::string_view detail,
                                std::string_view rate) {
  const double elapsed_s = std::chrono::duration<double>(now - start_).count();
  const double share = std::clamp(done, 0.0, 1.0);
  std::string text = fmt::format("{} ({:.0f} %), {}{}{}", detail, 100.0 * share, rate,
                                 rate.empty() ? "" : ", ", Duration(elapsed_s));
  // The rate so far predicts the rest once there is something to go on.
  if (share > 0.0 && share < 1.0 && elapsed_s >= 1.0)
    text += ", about " + Duration(elapsed_s * (1.0 - share) / share) + " left";
  Draw(text);
}

void ProgressLine::Stage(std::string_view text) {
  if (out_ == nullptr) return;
  StopTicker();
  {
    std::lock_guard lock(mutex_);
    stage_ = text;
  }
  std::lock_guard ticker_lock(ticker_mutex_);
  ticker_ = std::jthread([this](std::stop_token stop) {
    std::unique_lock lock(mutex_);
    while (!stop.stop_requested()) {
      const Clock::time_point now = Clock::now();
      if (now - start_ >= timing_.first_draw)
        Draw(fmt::format("{}, {}", stage_,
                         Duration(std::chrono::duration<double>(now - start_).count())));
      // Lines no more often than asked; the line in place once a second, its time counting.
      const auto wait = std::max<Clock::duration>(
          {std::chrono::seconds(1), lines_ ? timing_.min_interval : Clock::duration{},
           start_ + timing_.first_draw - Clock::now()});
      ticker_wake_.wait_for(lock, stop, wait, [] { return false; });
    }
  });
}

void ProgressLine::StopTicker() {
  // The ticker takes mutex_, never ticker_mutex_: joining while holding this one cannot deadlock.
  std::lock_guard ticker_lock(ticker_mutex_);
  if (!ticker_.joinable()) return;
  ticker_.request_stop();
  ticker_.join();
}

void ProgressLine::Clear() {
  if (out_ == nullptr) return;
  StopTicker();
  if (lines_) return;
  std::lock_guard lock(mutex_);
  if (!drawn_) return;
  std::fputs("\r\x1b[K", out_);
  std::fflush(out_);
  drawn_ = false;
}

}  // namespace hydroservo::cli
