#pragma once
// What the property suite's tests share (random_press_test.cc and its tune and identify checks):
// how many presses to draw and the replay a failure prints.

#include <algorithm>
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
