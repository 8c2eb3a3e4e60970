#include "model/plant.h"

namespace hydroservo {

int Plant::StateIndex(std::string_view name) const {
  const auto s = states();
  for (std::size_t i = 0; i < s.size(); ++i)
    if (s[i].name == name) return static_cast<int>(i);
  return -1;
}

int Plant::SignalIndex(std::string_view name) const {
  if (const int i = StateIndex(name); i >= 0) return i;
  const auto o = outputs();
  for (std::size_t j = 0; j < o.size(); ++j)
    if (o[j].name == name) return static_cast<int>(states().size() + j);
  return -1;
}

double Plant::Signal(int signal, double t_s, const StateVector& x, PlantMode mode) const {
  const int n = static_cast<int>(states().size());
  return signal < n ? x[static_cast<std::size_t>(signal)] : Output(signal - n, t_s, x, mode);
}

}  // namespace hydroservo
