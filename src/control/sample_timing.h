#pragma once
// The microcontroller's timing, one struct for every sampled controller kind: the keys are read,
// written, validated and copied once.

namespace hydroservo {

/// A sampled controller's clock, delay line, PWM and velocity filter. The sampled kinds'
/// options derive from it, so `o.sample_period_s` reads as before and a copy of the timing
/// from one kind to another is one assignment.
struct SampleTiming {
  double sample_period_s = 1e-3;  ///< T
  int delay_samples = 1;          ///< samples between a reading and its command (delay line)
  int dac_bits = 10;  ///< PWM duty resolution (plus a direction bit); 0: no quantization
  double derivative_filter_time_constant_s = 0.005;  ///< tau; 0: plain backward difference

  /// The timing alone, as another kind's options carry it.
  const SampleTiming& timing() const { return *this; }
  SampleTiming& timing() { return *this; }

  /// @throws std::invalid_argument "controller KEY = VALUE must be ..." for a period <= 0, a
  ///         delay outside [0, 1000], dac_bits outside [0, 24], a filter time constant < 0.
  void Validate() const;
};

}  // namespace hydroservo
