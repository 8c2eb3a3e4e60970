#pragma once

#include <string>

#include "io/scenario_file.h"

namespace hydroservo {

/// The reader's message for a scenario text read as file "s.toml", or "no error".
inline std::string ErrorOf(const std::string& text) {
  try {
    ParseScenario(text, "s.toml");
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace hydroservo
