#include "study/spread.h"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace hydroservo {
const char* ToString(SpreadShape shape) {
  switch (shape) {
    case SpreadShape::kNormal:
      return "normal";
    case SpreadShape::kTruncatedNormal:
      return "truncated_normal";
    case SpreadShape::kUniform:
      return "uniform";
    case SpreadShape::kLognormal:
      return "lognormal";
  }
  return "normal";  // unreachable: the switch names every shape (-Wswitch checks it)
}

SpreadShape ParseSpreadShape(const std::string& what, const std::string& name) {
  for (SpreadShape s : {SpreadShape::kNormal, SpreadShape::kTruncatedNormal, SpreadShape::kUniform,
                        SpreadShape::kLognormal})
    if (name == ToString(s)) return s;
  throw std::invalid_argument(fmt::format(
      "{}: unknown spread shape \"{}\"; allowed: normal, truncated_normal, uniform, lognormal",
      what, name));
}

double Draw(const Spread& spread, double nominal, std::mt19937_64& rng,
            std::normal_distribution<double>& normal) {
  const double r = spread.relative;
  switch (spread.shape) {
    case SpreadShape::kNormal:
      return nominal * (1.0 + r * normal(rng));
    case SpreadShape::kTruncatedNormal: {
      double z = normal(rng);
      while (std::abs(z) > kTruncationSigmas) z = normal(rng);
      return nominal * (1.0 + r * z);
    }
    case SpreadShape::kUniform:
      return nominal * (1.0 + r * std::uniform_real_distribution<double>(-1.0, 1.0)(rng));
    case SpreadShape::kLognormal: {
      const double s = std::sqrt(std::log1p(r * r));
      return nominal * std::exp(s * normal(rng) - 0.5 * s * s);
    }
  }
  return nominal;
}

}  // namespace hydroservo
