#pragma once
// The anti-windup rule of every PID-like law (the sampled and continuous PID, the press cycle's
// position and force loops), written once.

#include "control/control_law.h"

namespace hydroservo {

/// The rate (V/s) of a PID's integral term I for the loop error e (m for a position loop, N for
/// a force loop) and the command before saturation u = Kp e + I - Kd v + feedforward (V), with
/// the PID's Ki, output limit and anti-windup of `pid`:
///   none              Ki e
///   clamping          0 while u is at a limit and e pushes it further out (conditional
///                     integration), else Ki e
///   back-calculation  Ki e + (sat(u) - u) / Tt: the integral tracks the saturated command in Tt
/// The sampled laws add rate * T each sample; the continuous PID integrates it with the plant.
double IntegralRateVPerS(const LawOptions& pid, double error, double command_v);

}  // namespace hydroservo
