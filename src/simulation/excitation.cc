#include "simulation/excitation.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace hydroservo {

MultisineShape SchroederMultisine(const std::vector<double>& frequencies_hz,
                                  double peak_amplitude) {
  MultisineShape s;
  const double k_total = static_cast<double>(frequencies_hz.size());
  for (std::size_t k = 0; k < frequencies_hz.size(); ++k) {
    const double kk = static_cast<double>(k + 1);
    s.tones.push_back({1.0, frequencies_hz[k], -std::numbers::pi * kk * (kk - 1.0) / k_total});
  }
  // The peak over the slowest line's ten periods, on a grid fine for the fastest line.
  const double f_min = *std::min_element(frequencies_hz.begin(), frequencies_hz.end());
  const double f_max = *std::max_element(frequencies_hz.begin(), frequencies_hz.end());
  const Reference unit = Reference::Multisine(s);
  double peak = 0.0;
  const int points = static_cast<int>(std::ceil(10.0 / f_min * f_max * 200.0));
  for (int i = 0; i <= points; ++i)
    peak = std::max(peak, std::abs(unit.Value(10.0 / f_min * i / points)));
  for (Tone& t : s.tones) t.amplitude = peak_amplitude / peak;
  return s;
}

}  // namespace hydroservo
