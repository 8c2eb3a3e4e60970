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

TEST(ProgressLine, LinesModePrintsWholeLinesAndErasesNothing) {
  Captured out;
  {
    ProgressLine p("simulate", out.file(), {0ms, 0ms}, /*lines=*/true);
    p.Fraction(0.5, "t = 1 of 2 s");
    p.Clear();  // a log's line stays
    p.Fraction(0.75, "t = 1.5 of 2 s");
  }
  EXPECT_EQ(out.text(),
            "simulate: t = 1 of 2 s (50 %), 0 s\nsimulate: t = 1.5 of 2 s (75 %), 0 s\n");
}

TEST(ProgressLine, LinesModeStageGivesItsTextAsALine) {
  Captured out;
  {
    ProgressLine p("identify", out.file(), {0ms, std::chrono::hours(1)}, /*lines=*/true);
    p.Stage("fitting order 3");
    for (int i = 0; i < 200 && out.text().empty(); ++i) std::this_thread::sleep_for(5ms);
  }
  // Drawn once when started (the first-draw delay past), then not before the hour.
  EXPECT_EQ(out.text(), "identify: fitting order 3, 0 s\n");
}

TEST(ProgressLine, LinesModeKeepsItsInterval) {
  Captured out;
  ProgressLine p("sweep", out.file(), {0ms, std::chrono::hours(1)}, /*lines=*/true);
  for (int i = 0; i <= 100; ++i) p.Count(i, 100, "runs");
  EXPECT_EQ(out.text(), "sweep: 0/100 runs (0 %), 0 s\n");
}

TEST(ProgressLine, CountGivesItsRateAfterASecond) {
  Captured out;
  ProgressLine p("sweep", out.file(), {0ms, 0ms}, /*lines=*/true);
  std::this_thread::sleep_for(1100ms);
  p.Count(30, 100, "runs");
  EXPECT_THAT(out.text(),
              ::testing::MatchesRegex("sweep: 30/100 runs \\(30 %\\), [0-9.]+ runs/s, [0-9]+ s, "
                                      "about [0-9]+ s left\n"));
  // 30 runs in 1.1 s or more (a loaded machine sleeps longer): at most 27.3 runs/s, rounded.
  double rate = 0.0;
  ASSERT_EQ(std::sscanf(out.text().c_str(), "sweep: 30/100 runs (30 %%), %lf", &rate), 1);
  EXPECT_GT(rate, 0.0);
  EXPECT_LE(rate, 27.3);
}

TEST(ProgressLine, ProgressOptionWritesLinesToStderrWhateverItIs) {
  ProgressLine p("sweep", /*quiet=*/false, /*every_s=*/5);
  EXPECT_TRUE(p.enabled());  // stderr under ctest is a file, no terminal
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
