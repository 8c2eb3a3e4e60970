#pragma once
// The press cycle in the microcontroller: approach in position control, press at a force from the
// chamber pressure transducers, dwell, return in position control, with bumpless transfer.

#include <cstddef>
#include <optional>

#include "control/control_law.h"
#include "control/delay_line.h"
#include "control/filtered_difference.h"
#include "control/sample_timing.h"
#include "control/sampled_controller.h"
#include "sensors/potentiometer.h"
#include "sensors/pressure_transducer.h"

namespace hydroservo {

/// `[controller] kind = "press_cycle"`. Every sample T the microcontroller reads the position
/// (potentiometer) and the cap and rod pressures (transducers), estimates the piston force
/// F = A1 P1 - A2 P2, and runs one mode:
///   approach  position PID on the scenario's position reference (the PID of control_law.h:
///             u = Kp e + I - Kd v, clamping anti-windup, v the filtered difference);
///   press     force PI on press_force_n, entered at the first sample where F >= contact_force_n
///             or x >= press_position_m; the same law on (setpoint, F) with Kd = 0;
///   dwell     the press continued; the dwell starts at the first sample where |F - press_force_n|
///             <= dwell_band_n (and is not restarted if F leaves the band), and lasts dwell_s;
///   decompress  the force loop on a setpoint ramped from press_force_n down to 0 over
///             DecompressionS() (decompression_s, or press_force_n / decompression_rate_n_per_s),
///             entered at the dwell's end when that is > 0: the oil's compression is released
///             through the valve's metering, not at once by the return's command, so the piston
///             force does not swing past zero and the piston does not spring back faster than
///             the return (its start is held in return_start_s until the return);
///   return    position PID on a ramp from the position at the switch to return_position_m at
///             return_speed_m_s, held there.
/// Bumpless transfer: at a switch the new mode's integral is set to u_prev - (its proportional and
/// derivative terms now), so the command at the switch equals the previous sample's command.
/// The command then goes through the PWM (dac_bits) and the delay line, as pid_microcontroller's.
/// Its discrete states: press_mode (PressMode's index), measured_force_n, previous_command_v,
/// dwell_start_s (NaN before the dwell), return_start_s, return_start_m, pid_integral_v (the
/// running mode's), the velocity filter's, the delay line's; three noise generators (position,
/// cap and rod pressure).
///
/// Default force loop, for the example press (examples/press_single_rod.toml): at contact the
/// piston is nearly stopped against the workpiece, so the force integrates the valve's flows,
///   F' (1 + k_h / k_w) = (A1 beta / V1) Q_PA + (A2 beta / V2) Q_BT,
/// k_h = beta (A1^2 / V1 + A2^2 / V2) = 1.9e7 N/m the oil columns, k_w = 5e6 N/m the workpiece:
/// an integrator F / u = K_F / s with K_F ~ 6.1e4 N/(V s) near 5 kN. A PI on it with the valve
/// (w_e = 103 rad/s, zeta 0.7) and 1.5 samples of delay: Kp = 5e-4 V/N, Ki = 5e-3 V/(N s) cross
/// over at 32 rad/s with 44 deg of phase and 10.7 dB of gain margin. K_F grows with the
/// workpiece's stiffness toward 2.9e5 N/(V s) (a rigid one): these gains hold up to k_w ~ 5e7
/// N/m; scale force_kp_v_per_n and force_ki_v_per_n_s down by K_F's growth for a stiffer one.
struct PressCycleOptions : SampleTiming {
  double output_limit_v = 10.0;
  // Position PID (approach and return).
  double kp_v_per_m = 1000.0;
  /// 0 by default: the loop's integrator is the cylinder's. An integral would wind up to carry a
  /// ramp's command (6.6 V for the example's 0.1 m/s return) and overshoot the ramp's end by
  /// millimetres; without it the return lags its ramp by r' / (Kp K_v) = 6.6 mm and stops on
  /// the target less the command held from the press over Kp (~0.03 mm).
  double ki_v_per_m_s = 0.0;
  double kd_v_s_per_m = 7.4;
  // Force PI (press and dwell).
  double force_kp_v_per_n = 5e-4;
  double force_ki_v_per_n_s = 5e-3;
  // The cycle.
  double press_force_n = 5000.0;
  double contact_force_n = 1500.0;  ///< F >= this switches to press (contact detected)
  double press_position_m = 0.06;   ///< x >= this switches to press (a soft workpiece)
  double dwell_s = 0.5;
  double dwell_band_n = 50.0;  ///< |F - press_force_n| <= this starts the dwell
  double return_position_m = 0.0;
  double return_speed_m_s = 0.1;
  /// The force's ramp down to 0 after the dwell, before the return; 0 with a zero rate: none.
  double decompression_s = 0.0;
  double decompression_rate_n_per_s = 0.0;  ///< the same as a rate; 0 with a zero time: none

  /// The decompression's length (s): decompression_s, or press_force_n over the rate; 0: none.
  double DecompressionS() const {
    return decompression_rate_n_per_s > 0.0 ? press_force_n / decompression_rate_n_per_s
                                            : decompression_s;
  }

  /// @throws std::invalid_argument naming the key, its value and the rule: period > 0, delay in
  ///         [0, 1000], dac_bits in [0, 24], gains >= 0, output limit > 0, force_kp > 0,
  ///         0 < contact_force_n < press_force_n, dwell_s >= 0, dwell_band_n > 0,
  ///         return_speed_m_s > 0, press_position_m and return_position_m finite,
  ///         decompression_s and decompression_rate_n_per_s >= 0 and not both > 0.
  void Validate() const;
};

/// The cycle's modes; they run approach, press, dwell, decompress, return. The index is the
/// press_mode state's value, so the later decompression is last.
enum class PressMode { kApproach, kPress, kDwell, kReturn, kDecompress };

/// A1 and A2, which turn the chamber pressures into the piston force.
struct PistonAreas {
  double cap_m2;
  double rod_side_m2;
};

class PressCycleController final : public SampledController {
 public:
  /// @throws std::invalid_argument when the plant lacks position_m, cap_pressure_pa or
  ///         rod_pressure_pa (naming its kind), when a position lies outside the stroke, or as
  ///         the options' and sensors' Validate.
  PressCycleController(const PressCycleOptions& o, const PotentiometerOptions& position_sensor,
                       const PressureTransducerOptions& pressure_sensors, const PlantRanges& ranges,
                       const PistonAreas& areas, const Plant& plant);

  double sample_period_s() const override { return o_.sample_period_s; }
  double Sample(long k, const ReferenceSample& r, const PlantSignals& y,
                DiscreteState& x) const override;
  std::optional<double> NextCommand(const DiscreteState& x) const override {
    return delay_.Next(x);
  }

  /// The mode in the state x.
  PressMode mode(const DiscreteState& x) const { return Load(x).mode; }
  /// The force the controller estimated at the last sample (N).
  double measured_force_n(const DiscreteState& x) const { return Load(x).force_n; }
  /// The instant the dwell started, nullopt before.
  std::optional<double> dwell_start_s(const DiscreteState& x) const {
    return Load(x).dwell_start_s;
  }

 private:
  // The cycle's own states as fields, for one sample: loaded from the run's state, stored back.
  struct Cycle {
    PressMode mode;
    double force_n;
    double previous_command_v;  // saturated, before the PWM
    std::optional<double> dwell_start_s;
    double return_start_s, return_start_m;
    LawState integral;  // the running mode's integral (V)
  };
  Cycle Load(const DiscreteState& x) const;
  void Store(const Cycle& c, DiscreteState& x) const;
  // The mode at sample time t_s on the measurements; sets up the new mode's integral on a switch.
  void Advance(Cycle& c, double t_s, double x_m, double v_m_s, const ReferenceSample& r) const;
  LawInput PositionInput(const Cycle& c, double t_s, const ReferenceSample& r, double x_m,
                         double v_m_s) const;
  LawInput ForceInput(const Cycle& c, double t_s) const;
  // The mode after the dwell's end: the return, with its bumpless transfer.
  void StartReturn(Cycle& c, double t_s, double x_m, double v_m_s, const ReferenceSample& r) const;

  PressCycleOptions o_;
  PistonAreas areas_;
  Potentiometer position_sensor_;
  PressureTransducer pressure_sensor_;
  std::size_t position_noise_, cap_noise_, rod_noise_;
  LawOptions position_law_, force_law_;
  std::size_t cycle_;  // the first of the Cycle's seven states
  FilteredDifference velocity_;
  DelayLine delay_;
  double pwm_step_v_;
  int position_, cap_pressure_, rod_pressure_;
  // Without a position integral (Ki = 0) the transfer term would stay as an offset of u / Kp
  // after the return: it fades with kTransferFadeS instead, the command still continuous.
  double transfer_fade_;
};

}  // namespace hydroservo
