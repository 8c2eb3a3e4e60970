#pragma once
// What Scenario::Validate refuses a scenario with, for tests of its checks.

#include <stdexcept>
#include <string>

#include "simulation/scenario.h"

namespace hydroservo {

/// The std::invalid_argument text of s.Validate(), "no error" when it accepts s.
inline std::string ValidationErrorOf(const Scenario& s) {
  try {
    s.Validate();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace hydroservo
