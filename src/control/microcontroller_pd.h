#pragma once
// The paper's "discrete microcontroller block" (Fig. 15): a PD sampled by the PIC18F458.

#include <string>

#include "control/sample_timing.h"

namespace hydroservo {

/// Where the firmware runs with firmware = true: its C code compiled for the host (software in
/// the loop) or its ELF on an ATmega328P emulated by simavr (processor in the loop).
enum class FirmwareTarget { kHost, kAtmega328p };
/// "host", "atmega328p": the scenario's `[controller] target`.
const char* ToString(FirmwareTarget t);
/// @throws std::invalid_argument for a target other than the host without firmware = true.
void RequireFirmwareForTarget(bool firmware, FirmwareTarget t);

/// Sampled PD on the ADC's position reading: the sampled PID with Ki = 0 (AsLaw in
/// control/sampled_law.h). At each sample k it computes
///   v_k = a v_{k-1} + (1 - a) (y_k - y_{k-1}) / T,   a = exp(-T / tau)  (filtered difference)
///   u_k = q_DAC(sat(Kp (r_k - y_k) - Kd v_k))
/// and applies u_k `delay_samples` samples later (the paper's digital delay line), holding it
/// in between (zero-order hold).
struct MicrocontrollerPdOptions : SampleTiming {
  double kp_v_per_m = 1000.0;
  double kd_v_s_per_m = 7.4;
  double output_limit_v = 10.0;
  /// Run the fixed-point C firmware (firmware/hs_pid.c) instead of this floating-point model of
  /// it: software in the loop. Needs ADC and PWM quantization (the firmware works in counts).
  bool firmware = false;
  FirmwareTarget firmware_target = FirmwareTarget::kHost;  ///< needs firmware = true
  std::string firmware_elf;  ///< the ATmega328P's ELF; empty: the build's own

  /// @throws std::invalid_argument naming the field, its value and the rule.
  void Validate() const;
};

/// A PWM duty of dac_bits bits plus a direction bit (the PIC's CCP module driving the valve
/// amplifier): levels k * limit / (2^bits - 1) for |k| <= 2^bits - 1, so 0 V and +-limit are
/// exact. 0 for dac_bits = 0 (no quantization).
double PwmStepVolts(int dac_bits, double limit_v);
/// Saturated at +-limit, then rounded to the nearest multiple of step (half away from zero).
double QuantizeVolts(double limit_v, double step_v, double command_v);

}  // namespace hydroservo
