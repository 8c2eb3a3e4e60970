#pragma once
// Continuous to discrete (c2d) and back (d2c), as MATLAB's c2d and d2c.

#include <string>

#include "linear/transfer_function.h"

namespace hydroservo {

enum class DiscretizationMethod { kZoh, kFoh, kTustin, kBackwardEuler, kMatched };

/// "zoh", "foh", "tustin", "backward_euler" (or "euler"), "matched".
/// @throws std::invalid_argument naming the allowed methods.
DiscretizationMethod ParseDiscretizationMethod(const std::string& name);

/// - zoh: exact for inputs held between samples (matrix exponential);
/// - foh: exact for inputs linear between samples (triangle hold);
/// - tustin: s = c (z - 1) / (z + 1), c = 2 / T, or w / tan(w T / 2) with prewarp_rad_s = w;
/// - backward_euler: s = (z - 1) / (T z);
/// - matched: poles and finite zeros mapped by z = e^{sT}, zeros at infinity to z = -1 but one
///   (Franklin and Powell's convention, as GNU Octave's control package), the gain matched at
///   DC, or on the real axis at s = 0.1 k / T when a pole or zero sits at s = 0.
/// @throws std::invalid_argument for a discrete system or a non-positive sample time.
TransferFunction C2d(const TransferFunction& g, double sample_time_s, DiscretizationMethod method,
                     double prewarp_rad_s = 0.0);

/// Inverse of the zoh method: the matrix logarithm of the hold's exponential.
/// @throws std::invalid_argument when g is continuous or has a pole on the negative real axis
///         or at zero (no real logarithm).
TransferFunction D2cZoh(const TransferFunction& g);

}  // namespace hydroservo
