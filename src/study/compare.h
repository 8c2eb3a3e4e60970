#pragma once
// The paper's claim checked on equal terms: each controller on the same plant, the same
// microcontroller and the same references (the 39 mm step and the press stroke).

#include <optional>
#include <string>
#include <vector>

#include "simulation/metrics.h"
#include "simulation/simulator.h"

namespace hydroservo {

struct ComparisonRow {
  std::string controller;
  /// "file": the scenario's own [controller] as given (in floating point); "paper": the paper's
  /// PD gains; "designed": gains designed for the plant (ControllerFor).
  std::string origin;
  NamedValues gains;              ///< the gains that ran, by their scenario keys
  RunMetrics step;                ///< on the step
  std::string step_verdict;       ///< StepVerdict: settled, oscillating or unsettled
  RunMetrics press;               ///< on the press stroke
  double control_effort_v = 0.0;  ///< RMS valve command over the press stroke
  SignalLog step_signals, press_signals;
};

/// The two-chamber plant's velocity gains K_v (m/s per V, both > 0) at the base's initial
/// position, extending and retracting at kDirectionSpeedShare of each direction's full-opening
/// speed (study/loop_models.h), and the velocity feedforward the designs use with them: the
/// midpoint of 1 / K_v of the two directions, which leaves the same following error
/// |1/K_v - ff| v Kp^-1 per unit speed in either (a single-rod cylinder has no one 1 / K_v).
struct DirectionalVelocityGains {
  double extend_m_s_per_v, retract_m_s_per_v;
  double feedforward_v_s_per_m() const {
    return 0.5 * (1.0 / extend_m_s_per_v + 1.0 / retract_m_s_per_v);
  }
};
/// @throws std::invalid_argument for the paper's plant or one held by a spring.
DirectionalVelocityGains TwoChamberVelocityGains(const Scenario& base);

/// "pd" (the paper's gains), "pid", "statefb", "smc", "fl" (feedback linearization), in the
/// base's microcontroller (its sample period, delay, PWM and derivative filter; a press cycle's
/// too). The paper's plant: DesignLaw's gains. The two-chamber plant: pd and the PID's Kp, Ki,
/// Kd as on the paper's plant (LawOptions), the PID's velocity feedforward and the sliding
/// mode's K_v from TwoChamberVelocityGains.
/// @throws std::invalid_argument for another name, listing the allowed ones, and for statefb
///         and fl on the two-chamber plant (each says why).
ControllerOptions ControllerFor(const std::string& name, const Scenario& base);

/// What compare runs when no list is given: every controller the base's plant supports (pd, pid,
/// statefb, smc, fl on the paper's plant; pd, pid, smc on the two-chamber plant).
std::vector<std::string> DefaultComparedControllers(const Scenario& base);

/// The base as a position loop runs it: a press cycle's workpiece is removed, since the cycle
/// leaves position control at contact (a position loop on its approach would press the part at
/// full force); any other scenario as it is. `removed` says whether it was.
Scenario PositionLoopBase(const Scenario& base, bool* removed = nullptr);

/// The press stroke of PressStrokeShape's defaults (150 mm from 75 mm before mid-stroke), its
/// distances, speeds and acceleration scaled by the same factor to keep within 80 % of a shorter
/// stroke (the same motion in time); `scaled`, when given, says whether it was.
PressStrokeShape PressStrokeFor(const Scenario& base, bool* scaled = nullptr);

/// The step compare and tune run where the base has none: 39 mm from the initial position, or
/// half the room to the far end of a stroke too short for it.
StepShape ComparisonStep(const Scenario& base);

/// "a 39 mm step from 0 mm": the step the rows ran from the piston's initial position
/// `start_m`, as the summary and the figure name it ("a step to 50 mm from 100 mm" when the
/// reference's own initial value is not where the piston starts).
std::string DescribeStep(const StepShape& s, double start_m);

/// The base on PressStrokeFor's stroke from rest at its start, for as long as the stroke lasts
/// plus 0.5 s; a two-chamber base keeps its initial chamber pressures.
Scenario PressStrokeRun(const Scenario& base);

/// The base's own controller for `name` when it is that kind (pd: pd_microcontroller; pid,
/// statefb, smc, fl: that law's _microcontroller; a press cycle's position loop, its ApproachLaw,
/// for pd when its Ki is 0 and pid otherwise), in floating point; nullopt otherwise.
std::optional<ControllerOptions> FileController(const std::string& name, const Scenario& base);

/// Runs every controller in the base scenario's microcontroller (its sample period, delay and
/// PWM; the paper's when the base is not sampled) on the base's step (or ComparisonStep when its
/// reference is no step) and the press stroke, on PositionLoopBase: the base's own controller as
/// given (FileController), the others designed.
std::vector<ComparisonRow> CompareControllers(const Scenario& base,
                                              const std::vector<std::string>& names);

}  // namespace hydroservo
