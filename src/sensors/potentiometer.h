#pragma once
// Linear potentiometer on the piston rod read by the microcontroller's ADC (the paper's Fig. 17).

#include <cstdint>
#include <random>

namespace hydroservo {

struct PotentiometerOptions {
  double supply_voltage_v = 5.0;  ///< wiper voltage at the +half-stroke end; 0 V at the - end
  int adc_bits = 10;              ///< ADC resolution over 0..supply_voltage_v; 0: no quantization
  double noise_std_v = 0.0;       ///< white Gaussian noise on the wiper voltage
  std::uint64_t seed = 1;         ///< seed of the noise generator
};

/// Position -> wiper voltage -> ADC counts -> position as the controller sees it.
class Potentiometer {
 public:
  /// @throws std::invalid_argument for a non-positive supply, adc_bits outside [0, 24] or
  ///         negative noise.
  Potentiometer(const PotentiometerOptions& options, double half_stroke_m);

  double Voltage(double position_m) const;
  /// ADC reading of a voltage, clamped to [0, 2^bits - 1].
  std::int32_t Counts(double voltage_v) const;
  /// Position (m) that a count stands for.
  double PositionFromCounts(std::int32_t counts) const;
  /// One measurement: what the controller reads for the true position. `rng` is the run's noise
  /// generator (caller-owned, seeded with options().seed).
  double Measure(double position_m, std::mt19937_64& rng) const;
  /// The ADC reading itself for a measurement, noise included.
  /// @pre adc_bits > 0.
  std::int32_t MeasureCounts(double position_m, std::mt19937_64& rng) const;

  const PotentiometerOptions& options() const { return options_; }
  /// Position step of one ADC count (m), 0 without quantization.
  double resolution_m() const;

 private:
  double NoisyPosition(double position_m, std::mt19937_64& rng) const;

  PotentiometerOptions options_;
  double half_stroke_m_;
  double volts_per_m_;
  double max_counts_;
  double counts_per_m_;  // max_counts / stroke
  double m_per_count_;
};

}  // namespace hydroservo
