#pragma once
// A pressure transducer on a chamber read by the microcontroller's ADC: the pressure, plus white
// Gaussian noise, clamped to the transducer's range, quantized by the ADC over that range.

#include <cstdint>
#include <optional>
#include <random>

namespace hydroservo {

/// One transducer model, as `[pressure_sensors]` sets it (the cap and rod transducers share it).
struct PressureTransducerOptions {
  double min_pressure_pa = 0.0;  ///< the reading at 0 counts
  /// The reading at full scale; nullopt: the plant's supply pressure.
  std::optional<double> max_pressure_pa;
  int adc_bits = 12;          ///< ADC resolution over the range; 0: no quantization
  double noise_std_pa = 0.0;  ///< white Gaussian noise on the pressure, before the ADC
  std::uint64_t seed = 1;     ///< seed of the noise generators (see PressureTransducer)

  /// @throws std::invalid_argument naming the key, its value and the rule: adc_bits in [0, 24],
  ///         noise_std_pa >= 0 and finite, min_pressure_pa finite and below max_pressure_pa
  ///         (`supply_pressure_pa` when max_pressure_pa is unset).
  void Validate(double supply_pressure_pa) const;
};

/// Pressure -> noisy, clamped pressure -> ADC counts -> the pressure the controller sees.
/// Counts k = round((p - min) / step) in [0, 2^bits - 1], step = (max - min) / (2^bits - 1), so
/// both ends of the range are exact levels (as the potentiometer's ADC).
class PressureTransducer {
 public:
  /// @throws std::invalid_argument as PressureTransducerOptions::Validate.
  PressureTransducer(const PressureTransducerOptions& options, double supply_pressure_pa);

  /// One measurement of the true pressure; `rng` is this transducer's noise generator.
  double Measure(double pressure_pa, std::mt19937_64& rng) const;
  /// The ADC counts of a (noise-free) pressure, clamped to [0, 2^bits - 1].
  /// @pre adc_bits > 0.
  std::int32_t Counts(double pressure_pa) const;

  /// The pressure of one ADC count (Pa), 0 without quantization.
  double resolution_pa() const { return step_pa_; }

 private:
  PressureTransducerOptions options_;
  double min_pa_, max_pa_;
  double step_pa_;     // 0: no quantization
  double max_counts_;  // 2^bits - 1
};

/// The noise generator of transducer `channel` (0: cap, 1: rod, ...): independent streams from
/// one seed, seeded with the sequence (seed, channel).
std::mt19937_64 TransducerNoise(std::uint64_t seed, int channel);

}  // namespace hydroservo
