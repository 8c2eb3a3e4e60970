#pragma once
// A control law in the microcontroller: sampled every T, the position read by the ADC, the load
// pressure by the pressure transducers' ADC, the velocity by the filtered difference, the output
// through the PWM and the delay line.

#include <cstddef>
#include <optional>
#include <string>

#include "control/control_law.h"
#include "control/controller.h"
#include "control/delay_line.h"
#include "control/discrete_state.h"
#include "control/filtered_difference.h"
#include "control/microcontroller_pd.h"
#include "control/sample_timing.h"
#include "model/parameters.h"

namespace hydroservo {

struct MicrocontrollerLawOptions : SampleTiming {
  LawOptions law;
  int pressure_adc_bits = 12;  ///< P_L from two transducers, quantized over [-P_s, P_s]
  /// A PID run by the fixed-point C firmware (software in the loop); its clamping anti-windup,
  /// no feedforward.
  bool firmware = false;
  FirmwareTarget firmware_target = FirmwareTarget::kHost;  ///< needs firmware = true
  std::string firmware_elf;  ///< the ATmega328P's ELF; empty: the build's own

  /// @throws std::invalid_argument naming the field, its value and the rule.
  void Validate() const;
};

/// The paper's PD is the PID with Ki = 0: one implementation for both.
MicrocontrollerLawOptions AsLaw(const MicrocontrollerPdOptions& pd);

/// The law on the true position, velocity and load pressure, evaluated continuously.
struct ContinuousLawOptions {
  LawOptions law;
  void Validate() const { law.Validate(); }
};

/// The sampled pipeline on measured signals: filtered difference, law, PWM, delay line. Its
/// discrete states: pid_integral_v (a PID's), the filter's, the delay line's.
class SampledLaw {
 public:
  /// `p`: the paper plant's parameters (null for another plant; pressure_full_scale_pa then sets
  /// the pressure ADC's range). Declares its states in `layout`.
  SampledLaw(const MicrocontrollerLawOptions& o, const PlantParameters* p,
             double pressure_full_scale_pa, DiscreteStateLayout& layout);
  /// Sample k on the state x: returns the command applied from now on.
  double Sample(DiscreteState& x, const ReferenceSample& r, double measured_position_m,
                double load_pressure_pa) const;
  std::optional<double> NextCommand(const DiscreteState& x) const { return delay_.Next(x); }

 private:
  MicrocontrollerLawOptions o_;
  const PlantParameters* p_;
  std::optional<std::size_t> integral_;  // a PID's
  FilteredDifference velocity_;
  DelayLine delay_;
  double pwm_step_v_, pressure_step_pa_;
};

}  // namespace hydroservo
