#pragma once
// Loop building and pole placement for the paper's structure: a PD (or PID) in series with a
// third-order plant b0 / (s^3 + a2 s^2 + a1 s + a0), unity negative feedback (eq. 13-15).

#include <string>
#include <vector>

#include "linear/transfer_function.h"

namespace hydroservo {

/// C(s) = Kp + Ki / s + Kd s / (Tf s + 1) as numerator and denominator (Ki = 0 and Tf = 0 give the
/// paper's PD, Kp + Kd s). C alone may be improper; the loop C G must not be.
struct PidTransfer {
  double kp = 0.0, ki = 0.0, kd = 0.0, tf_s = 0.0;
  Polynomial Numerator() const;
  Polynomial Denominator() const;
};

/// L(s) = C(s) G(s).  @throws std::invalid_argument when L is improper.
TransferFunction LoopTransfer(const PidTransfer& c, const TransferFunction& plant);

struct Placement {
  bool reachable = false;
  double kp = 0.0, ki = 0.0, kd = 0.0;
  std::vector<Complex> poles;  ///< the closed-loop poles the gains give
  std::string reason;          ///< why the structure cannot reach the wanted poles
};

/// PD gains that give the closed-loop characteristic polynomial prod (s - p_i) for three wanted
/// poles. The PD leaves the s^2 coefficient at a2, so the poles must sum to -a2.
Placement PlacePd(const TransferFunction& plant, const std::vector<Complex>& poles);
/// PD for a dominant pair with damping zeta and natural frequency wn; the third pole is then
/// forced to -(a2 - 2 zeta wn), which must be negative (stable).
Placement PlacePd(const TransferFunction& plant, double zeta, double wn_rad_s);
/// PID (no filter) for four wanted poles; they must sum to -a2.
Placement PlacePid(const TransferFunction& plant, const std::vector<Complex>& poles);

}  // namespace hydroservo
