#include "sensors/potentiometer.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace hydroservo {

Potentiometer::Potentiometer(const PotentiometerOptions& options, double half_stroke_m)
    : options_(options), half_stroke_m_(half_stroke_m) {
  if (!(options.supply_voltage_v > 0.0) || !std::isfinite(options.supply_voltage_v))
    throw std::invalid_argument(
        fmt::format("sensor supply_voltage_v = {:g} must be > 0", options.supply_voltage_v));
  if (options.adc_bits < 0 || options.adc_bits > 24)
    throw std::invalid_argument(fmt::format(
        "sensor adc_bits = {} must be in [0, 24] (0: no quantization)", options.adc_bits));
  if (!(options.noise_std_v >= 0.0) || !std::isfinite(options.noise_std_v))
    throw std::invalid_argument(
        fmt::format("sensor noise_std_v = {:g} must be >= 0", options.noise_std_v));
  volts_per_m_ = options.supply_voltage_v / (2.0 * half_stroke_m);
  max_counts_ = std::ldexp(1.0, options.adc_bits) - 1.0;
  counts_per_m_ = max_counts_ / (2.0 * half_stroke_m);
  m_per_count_ = 1.0 / counts_per_m_;
}

double Potentiometer::Voltage(double position_m) const {
  return std::clamp((position_m + half_stroke_m_) * volts_per_m_, 0.0, options_.supply_voltage_v);
}

std::int32_t Potentiometer::Counts(double voltage_v) const {
  // Clamped first, so adding 0.5 and truncating rounds half up within the cast's range.
  const double scaled =
      std::clamp(voltage_v / options_.supply_voltage_v * max_counts_, 0.0, max_counts_);
  return static_cast<std::int32_t>(scaled + 0.5);
}

double Potentiometer::PositionFromCounts(std::int32_t counts) const {
  return counts * m_per_count_ - half_stroke_m_;
}

double Potentiometer::resolution_m() const { return options_.adc_bits == 0 ? 0.0 : m_per_count_; }

double Potentiometer::Measure(double position_m, std::mt19937_64& rng) const {
  if (options_.adc_bits == 0) return NoisyPosition(position_m, rng);
  return PositionFromCounts(MeasureCounts(position_m, rng));
}

std::int32_t Potentiometer::MeasureCounts(double position_m, std::mt19937_64& rng) const {
  // The ADC rounds (x + half_stroke) * counts_per_m, which is V / V_supply * max_counts.
  const double counts = std::clamp(
      (NoisyPosition(position_m, rng) + half_stroke_m_) * counts_per_m_, 0.0, max_counts_);
  return static_cast<std::int32_t>(counts + 0.5);
}

double Potentiometer::NoisyPosition(double position_m, std::mt19937_64& rng) const {
  // Wiper noise in volts is position noise of noise / volts_per_m.
  double x_m = position_m;
  if (options_.noise_std_v > 0.0)
    x_m += std::normal_distribution<double>(0.0, options_.noise_std_v)(rng) / volts_per_m_;
  return std::clamp(x_m, -half_stroke_m_, half_stroke_m_);
}

}  // namespace hydroservo
