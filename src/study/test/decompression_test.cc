// The press cycle's decompression (issue 27 section 3): releasing the pressing force at once
// pulls the piston back on its compressed oil, a reverse piston-force spike and a spring-back
// above the return speed; ramping the force down first bounds both. Each press is run with and
// without it, so the bounds are seen to fail without.

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>

#include <gtest/gtest.h>

#include "io/scenario_file.h"
#include "simulation/simulator.h"

namespace hydroservo {
namespace {

struct Release {
  double reverse_force_n;   // the most the piston pulled, max(-F)
  double return_speed_m_s;  // the fastest it retracted, max(-v)
};

// From the dwell's end, the last output instant the workpiece force is within the dwell band
// below the setpoint (the release starts there, at once or ramped).
Release ReleaseOf(const Scenario& s) {
  const PressCycleOptions& c = std::get<PressCycleOptions>(s.controller);
  const SimulationResult r = Simulate(s);
  const auto f = r.signals.Column("piston_force_n");
  const auto w = r.signals.Column("external_force_n");
  const auto v = r.signals.Column("velocity_m_s");
  std::size_t start = w.size();
  for (std::size_t i = 0; i < w.size(); ++i)
    if (w[i] >= c.press_force_n - c.dwell_band_n) start = i;
  EXPECT_LT(start, w.size()) << "the press never reached its force";
  Release out{0.0, 0.0};
  for (std::size_t i = start; i < f.size(); ++i) {
    out.reverse_force_n = std::max(out.reverse_force_n, -f[i]);
    out.return_speed_m_s = std::max(out.return_speed_m_s, -v[i]);
  }
  return out;
}

// The release of s's press at once and ramped over decompression_s.
std::pair<Release, Release> Releases(Scenario s, double decompression_s) {
  PressCycleOptions& c = std::get<PressCycleOptions>(s.controller);
  c.decompression_s = 0.0;
  const Release abrupt = ReleaseOf(s);
  c.decompression_s = decompression_s;
  s.duration_s += decompression_s;
  return {abrupt, ReleaseOf(s)};
}

TEST(Decompression, ExamplePressReleasesWithoutAReverseForceSpike) {
  const Scenario s = LoadScenario(std::string(HYDROSERVO_EXAMPLES_DIR) + "/press_single_rod.toml");
  // 5 kN released at once pulls the piston back with 256 N (5 %), over 0.2 s with 97 N: about
  // the friction and the return's acceleration.
  const auto [abrupt, ramped] = Releases(s, 0.2);
  EXPECT_GT(abrupt.reverse_force_n, 0.04 * 5000.0);
  EXPECT_LT(ramped.reverse_force_n, 0.025 * 5000.0);
  EXPECT_LE(ramped.return_speed_m_s, 0.1 * 1.01);
}

TEST(Decompression, SlowReturnSpringsBackOnlyWithoutIt) {
  Scenario s = LoadScenario(std::string(HYDROSERVO_EXAMPLES_DIR) + "/press_single_rod.toml");
  PressCycleOptions& c = std::get<PressCycleOptions>(s.controller);
  c.press_force_n = 10000.0;
  c.return_speed_m_s = 0.03;
  // The oil's compression released at once drives the piston back 3.6 % above the return's
  // speed; ramped, it follows the ramp within 0.2 %.
  const auto [abrupt, ramped] = Releases(s, 0.2);
  EXPECT_GT(abrupt.return_speed_m_s, 1.02 * 0.03);
  EXPECT_LT(ramped.return_speed_m_s, 1.01 * 0.03);
  EXPECT_LT(ramped.reverse_force_n, 0.7 * abrupt.reverse_force_n);
}

TEST(Decompression, RateIsTheSameRampAsItsTime) {
  Scenario s = LoadScenario(std::string(HYDROSERVO_EXAMPLES_DIR) + "/press_single_rod.toml");
  PressCycleOptions& c = std::get<PressCycleOptions>(s.controller);
  s.duration_s += 0.2;
  c.decompression_s = 0.2;
  const Release by_time = ReleaseOf(s);
  c.decompression_s = 0.0;
  c.decompression_rate_n_per_s = 25000.0;  // 5000 N over 0.2 s
  EXPECT_EQ(c.DecompressionS(), 0.2);
  const Release by_rate = ReleaseOf(s);
  EXPECT_EQ(by_rate.reverse_force_n, by_time.reverse_force_n);
  c.decompression_s = 0.2;
  EXPECT_THROW(c.Validate(), std::invalid_argument);
}

}  // namespace
}  // namespace hydroservo
