#pragma once
// A scenario as Python holds it: the TOML table it was read from (for to_dict and further
// overrides, as the CLI's sweep applies them) and the checked Scenario.

#include <string>

#include <toml++/toml.h>

#include "simulation/scenario.h"

namespace hydroservo::python {

struct PyScenario {
  toml::table table;  ///< the keys the file, the dict or the overrides set; absent keys: defaults
  std::string file;   ///< names it in messages: the path, "<dict>" or "<default>"
  Scenario scenario;
};

}  // namespace hydroservo::python
