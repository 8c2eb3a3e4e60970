#include "cli/progress.h"

#include <chrono>
#include <cstdio>
#include <string>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace hydroservo::cli {
namespace {

using ::testing::HasSubstr;
using namespace std::chrono_literals;

// What the line wrote to a file (a file is no terminal: no width limit).
class Captured {
 public:
  Captured() : file_(std::tmpfile()) {}
  ~Captured() { std::fclose(file_); }
  std::FILE* file() { return file_; }
  std::string text() {
    std::fflush(file_);
    std::rewind(file_);
    std::string out;
    for (int c; (c = std::fgetc(file_)) != EOF;) out += static_cast<char>(c);
    return out;
  }

 private:
  std::FILE* file_;
};

int Draws(const std::string& text) {
  int n = 0;
  for (char c : text) n += c == '\r';
  return n;
}

TEST(ProgressLine, DrawsCountShareAndTimeThenClearsTheLine) {
  Captured out;
  {
    ProgressLine p("sweep", out.file(), {0ms, 0ms});
    p.Count(25, 100, "runs");
    EXPECT_EQ(out.text(), "\rsweep: 25/100 runs (25 %), 0 s\x1b[K");
  }
  // The destructor erases what was drawn: the terminal is left as it was.
  EXPECT_THAT(out.text(), ::testing::EndsWith("\r\x1b[K"));
}

TEST(ProgressLine, RateLimitDrawsTheFirstUpdateOnly) {
  Captured out;
  ProgressLine p("simulate", out.file(), {0ms, std::chrono::hours(1)});
  for (int i = 0; i <= 1000; ++i) p.Count(i, 1000, "samples");
  EXPECT_EQ(Draws(out.text()), 1);
  EXPECT_THAT(out.text(), HasSubstr("0/1000 samples (0 %)"));
}

TEST(ProgressLine, EveryUpdateDrawsWithoutALimit) {
  Captured out;
  ProgressLine p("simulate", out.file(), {0ms, 0ms});
  for (int i = 0; i < 10; ++i) p.Fraction(i / 10.0, "t");
  EXPECT_EQ(Draws(out.text()), 10);
  EXPECT_THAT(out.text(), HasSubstr("t (90 %)"));
}

TEST(ProgressLine, ShortWorkDrawsNothingAndClearsNothing) {
  Captured out;
  {
    ProgressLine p("plot", out.file(), {std::chrono::hours(1), 0ms});
    p.Count(1, 2, "figures");
    p.Stage("drawing");
    p.Clear();
  }
  EXPECT_EQ(out.text(), "");
}

TEST(ProgressLine, StageShowsItsTextWithoutACount) {
  Captured out;
  {
    ProgressLine p("reproduce", out.file(), {0ms, 0ms});
    p.Stage("running the paper's experiments");
    // The ticker draws at once when the first-draw delay has passed.
    for (int i = 0; i < 200 && out.text().empty(); ++i) std::this_thread::sleep_for(5ms);
  }
  EXPECT_THAT(out.text(), HasSubstr("\rreproduce: running the paper's experiments, 0 s\x1b[K"));
  EXPECT_THAT(out.text(), ::testing::EndsWith("\r\x1b[K"));
}

TEST(ProgressLine, SilentWithoutAStream) {
  ProgressLine p("sweep", nullptr);
  EXPECT_FALSE(p.enabled());
  p.Count(1, 2, "runs");  // no stream to write to: nothing happens
  p.Stage("x");
  p.Clear();
}

TEST(ProgressWanted, QuietWins) { EXPECT_FALSE(ProgressWanted(true)); }

}  // namespace
}  // namespace hydroservo::cli
