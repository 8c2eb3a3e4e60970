#pragma once
// The loop a sampled controller closes, exactly in z: the plant behind the controller's
// zero-order hold and its computation delay, sampled at the controller's period, in series with
// the controller's own difference equation. ComputeMargins on it gives the sampled loop's margins,
// with no Pade approximation of the hold or the delay.

#include "linear/transfer_function.h"

namespace hydroservo {

/// The sampled PID as the microcontroller runs it (control_law.cc, filtered_difference.h; the
/// paper's PD is Ki = 0, a PI Kd = 0):
///   u_k = Kp e_k + I_k - Kd v_k,   I_{k+1} = I_k + Ki T e_k,
///   v_k = a v_{k-1} + (1 - a) (y_k - y_{k-1}) / T,   a = exp(-T / tau) (tau = 0: a = 0),
/// with e_k = r_k - y_k. The derivative acts on the measurement, which changes the response to
/// the reference but not the loop.
struct SampledPid {
  double kp = 0.0, ki = 0.0, kd = 0.0;
  double filter_time_constant_s = 0.0;  ///< tau of the velocity's low-pass, s

  /// C(z) from the measured output to the command, negated (u = -C y for r = 0):
  /// Kp + Ki T / (z - 1) + Kd (1 - a) (z - 1) / (T (z - a)); no pole at z = 1 when Ki = 0.
  /// @throws std::invalid_argument for a sample period <= 0.
  TransferFunction Transfer(double sample_period_s) const;
};

/// The plant G(s) driven through a zero-order hold (the command u_k held on [kT, (k+1)T)) and a
/// delay of delay_s, sampled at t = kT: exact for any delay, a fractional number of samples
/// included. With delay_s = (l + f) T, 0 <= f < 1, the held and delayed input is u_{k-l-1} on
/// [kT, kT + fT) and u_{k-l} after it, so x_{k+1} = Phi x_k + Gamma_1 u_{k-l-1} + Gamma_0 u_{k-l}
/// with Gamma_0 = int_0^{(1-f)T} e^{As} ds B and Gamma_1 = e^{A(1-f)T} int_0^{fT} e^{As} ds B
/// (the modified z-transform), the older input kept as one more state and z^-l applied after.
/// Each integral is the corner of the exponential of the augmented matrix [[A, B], [0, 0]] on a
/// balanced realization. delay_s = 0 is MATLAB's c2d(G, T, 'zoh').
/// @throws std::invalid_argument for a discrete plant, a sample period <= 0 or a delay < 0 (or
///         not finite).
TransferFunction HeldAndDelayed(const TransferFunction& plant, double sample_period_s,
                                double delay_s);

/// L(z) = C(z) HeldAndDelayed(G)(z): the sampled loop broken at the command. The DAC (PWM) and
/// the ADC convert volts to volts and counts back to the plant's units, gains of 1; their
/// quantization is taken as a gain of 1 (its describing function for signals of many steps).
/// @throws std::invalid_argument as HeldAndDelayed, or for a loop that is improper.
TransferFunction SampledLoopTransfer(const SampledPid& c, const TransferFunction& plant,
                                     double sample_period_s, double delay_s);

}  // namespace hydroservo
