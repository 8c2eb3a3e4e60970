#include "model/plant.h"

namespace hydroservo {

int Plant::StateIndex(std::string_view name) const {
  const auto s = states();
  for (std::size_t i = 0; i < s.size(); ++i)
    if (s[i].name == name) return static_cast<int>(i);
  return -1;
}

}  // namespace hydroservo
