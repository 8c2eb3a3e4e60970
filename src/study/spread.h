#pragma once
// A Monte Carlo spread of one scenario key about its nominal value: the shape of the draw and
// its width, as a robustness study names them per key (Simulink's parameter variants,
// python-control's Monte Carlo examples).

#include <random>
#include <string>

namespace hydroservo {

/// normal: nominal (1 + r z), z ~ N(0, 1) (the default: today's draws bit for bit);
/// truncated_normal: the same with |z| <= kTruncationSigmas (redrawn beyond);
/// uniform: nominal (1 + r u), u ~ U(-1, 1): r is the tolerance band's half width;
/// lognormal: nominal exp(s z - s^2 / 2), s^2 = ln(1 + r^2): the mean is the nominal value and
/// the standard deviation r times it, as the normal's, but a draw never changes sign or reaches
/// 0 (a 30 % normal spread on a bulk modulus of 1.4 GPa drew 4.5e7 Pa).
enum class SpreadShape { kNormal, kTruncatedNormal, kUniform, kLognormal };

inline constexpr double kTruncationSigmas = 3.0;

struct Spread {
  std::string key;
  double relative;  ///< the standard deviation (uniform: the half width) relative to the nominal
  SpreadShape shape = SpreadShape::kNormal;
};

/// The shape's name as --spread KEY=REL:SHAPE spells it.
const char* ToString(SpreadShape shape);

/// @throws std::invalid_argument naming `what`, the name and the allowed ones.
SpreadShape ParseSpreadShape(const std::string& what, const std::string& name);

/// One draw of `spread` about `nominal`. Normal and lognormal draws take their z from `normal`,
/// which a study shares across its keys (so that a study of normal spreads draws as before).
double Draw(const Spread& spread, double nominal, std::mt19937_64& rng,
            std::normal_distribution<double>& normal);

}  // namespace hydroservo
