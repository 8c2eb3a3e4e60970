#pragma once
// What the property suite's tests share (random_press_test.cc and its tune and identify checks):
// how many presses to draw and the replay a failure prints.

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "io/scenario_toml.h"
#include "study/test/random_press.h"

namespace hydroservo::random_press {

#if defined(__SANITIZE_ADDRESS__)
inline constexpr int kPressesInCi = 40;  // the sanitizer build runs about 20 times slower
#else
inline constexpr int kPressesInCi = 400;
#endif

/// HYDROSERVO_RANDOM_PRESSES, or kPressesInCi.
inline int PressCount() {
  const char* n = std::getenv("HYDROSERVO_RANDOM_PRESSES");
  return n ? std::max(1, std::atoi(n)) : kPressesInCi;
}

/// The k-th press's seed: from 25000, or from HYDROSERVO_RANDOM_PRESS_SEED to replay one
/// (HYDROSERVO_RANDOM_PRESS_SEED=27310 HYDROSERVO_RANDOM_PRESSES=1 runs that seed alone).
inline std::uint64_t SeedOf(int k) {
  const char* first = std::getenv("HYDROSERVO_RANDOM_PRESS_SEED");
  return (first ? std::strtoull(first, nullptr, 10) : 25000) + static_cast<std::uint64_t>(k);
}

/// Whether the draw is large enough for the suite's counts (some firmware runs, some models
/// identified) to mean anything: not when one seed is replayed.
inline bool CountsHold(int presses) { return presses >= 20; }

/// The seed, the press and the scenario as TOML, for `hydroservo simulate replay.toml`.
inline std::string Replay(const PressDraw& d) {
  return "seed " + std::to_string(d.seed) + ": " + d.summary + "\n--- replay.toml ---\n" +
         ScenarioToToml(d.scenario);
}

/// The [controller] kind of a scenario, as its TOML spells it.
inline std::string KindOf(const Scenario& s) {
  const std::string toml = ScenarioToToml(s);
  const std::size_t at = toml.find("kind = \"", toml.find("[controller]")) + 8;
  return toml.substr(at, toml.find('"', at) - at);
}

}  // namespace hydroservo::random_press
