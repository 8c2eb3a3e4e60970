#include "sensors/pressure_transducer.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace hydroservo {

void PressureTransducerOptions::Validate(double supply_pressure_pa) const {
  if (adc_bits < 0 || adc_bits > 24)
    throw std::invalid_argument(fmt::format(
        "pressure_sensors adc_bits = {} must be in [0, 24] (0: no quantization)", adc_bits));
  if (!(noise_std_pa >= 0.0) || !std::isfinite(noise_std_pa))
    throw std::invalid_argument(
        fmt::format("pressure_sensors noise_std_pa = {:g} must be >= 0", noise_std_pa));
  if (!std::isfinite(min_pressure_pa))
    throw std::invalid_argument(
        fmt::format("pressure_sensors min_pressure_pa = {:g} must be finite", min_pressure_pa));
  const double max_pa = max_pressure_pa.value_or(supply_pressure_pa);
  if (!std::isfinite(max_pa) || !(max_pa > min_pressure_pa))
    throw std::invalid_argument(fmt::format(
        "pressure_sensors max_pressure_pa = {:g}{} must be finite and above min_pressure_pa = {:g}",
        max_pa, max_pressure_pa ? "" : " (the plant's supply_pressure_pa, as it is unset)",
        min_pressure_pa));
}

PressureTransducer::PressureTransducer(const PressureTransducerOptions& options,
                                       double supply_pressure_pa)
    : options_(options),
      min_pa_(options.min_pressure_pa),
      max_pa_(options.max_pressure_pa.value_or(supply_pressure_pa)) {
  options.Validate(supply_pressure_pa);
  max_counts_ = std::ldexp(1.0, options.adc_bits) - 1.0;
  step_pa_ = options.adc_bits == 0 ? 0.0 : (max_pa_ - min_pa_) / max_counts_;
}

std::int32_t PressureTransducer::Counts(double pressure_pa) const {
  // Clamped first, so adding 0.5 and truncating rounds half up within the cast's range.
  const double counts = std::clamp((pressure_pa - min_pa_) / step_pa_, 0.0, max_counts_);
  return static_cast<std::int32_t>(counts + 0.5);
}

double PressureTransducer::Measure(double pressure_pa, std::mt19937_64& rng) const {
  double p = pressure_pa;
  if (options_.noise_std_pa > 0.0)
    p += std::normal_distribution<double>(0.0, options_.noise_std_pa)(rng);
  p = std::clamp(p, min_pa_, max_pa_);
  if (step_pa_ == 0.0) return p;
  return min_pa_ + Counts(p) * step_pa_;
}

std::mt19937_64 TransducerNoise(std::uint64_t seed, int channel) {
  std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                    static_cast<std::uint32_t>(channel)};
  return std::mt19937_64(seq);
}

}  // namespace hydroservo
