#pragma once
// The Routh-Hurwitz table of a characteristic polynomial, and the stable gain range of the
// paper's PD on a third-order plant.

#include <optional>
#include <string>
#include <vector>

#include "linear/polynomial.h"
#include "linear/transfer_function.h"

namespace hydroservo {

struct RouthTable {
  std::vector<std::vector<double>> rows;  ///< rows s^n ... s^0
  int rhp_roots = 0;                      ///< sign changes in the first column
  bool stable = false;                    ///< all roots in the open left half plane
  /// "epsilon" when a zero leading entry was replaced by a small positive number, "auxiliary"
  /// when a zero row was replaced by the derivative of the auxiliary polynomial (roots symmetric
  /// about the origin, some on the imaginary axis possibly); empty otherwise.
  std::string special_case;
};

/// @throws std::invalid_argument for a constant polynomial.
RouthTable Routh(const Polynomial& characteristic);

/// The open interval of Kp for which the unity-feedback loop with C(s) = Kp + Kd s around
/// plant = b0 / (s^3 + a2 s^2 + a1 s + a0) is stable, from the cubic's Hurwitz conditions
/// (all coefficients positive, a2 (a1 + b0 Kd) > a0 + b0 Kp). nullopt when no Kp works.
/// @throws std::invalid_argument when the plant is not of that form.
struct GainRange {
  double min, max;
};
std::optional<GainRange> PdStableKpRange(const TransferFunction& plant, double kd);

}  // namespace hydroservo
