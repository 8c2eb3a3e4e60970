#pragma once
// Optimization-based tuning on the nonlinear model: the gains that minimize the time-weighted
// absolute error (ITAE) of the loop's runs, subject to gain and phase margins of the linearized
// loop on every model of study/loop_models.h. NLopt's COBYLA (Debian's libnlopt-cxx-dev) does the
// search.
//
// Position loop: the ITAE of the scenario's reference plus that of the press stroke, each over
// the starting design's, on PositionLoopBase (a press cycle's workpiece removed; a press cycle's
// position PID runs as the pid_microcontroller it is on the approach, and its step is 39 mm from
// its initial position). Force loop (a press cycle): the ITAE of the piston force against
// press_force_n from contact over the starting design's press and dwell, over the start's.

#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "linear/frequency_response.h"
#include "linear/transfer_function.h"
#include "simulation/simulator.h"
#include "study/loop_models.h"

namespace hydroservo {

struct TuningProgress {
  int evaluation;       ///< objective evaluations so far (each runs the loop's simulations)
  int max_evaluations;  ///< the limit
  double best_objective;
};

/// Which loop is tuned: the position loop, or a press cycle's force loop.
enum class TuningLoop { kPosition, kForce };
/// "position", "force".
std::string ToString(TuningLoop loop);
/// @throws std::invalid_argument naming --loop and the allowed names.
TuningLoop ParseTuningLoop(const std::string& name);

struct TuningOptions {
  /// "pd" or "pid" for the position loop; empty: the family of the scenario's controller
  /// (pd_microcontroller, pd_continuous: pd; pid_*: pid; press_cycle: pd when its position Ki is
  /// 0, else pid). The force loop takes none (it tunes the press cycle's PI).
  std::string controller;
  double min_gain_margin_db = 6.0;
  double min_phase_margin_deg = 45.0;
  int max_evaluations = 150;
  TuningLoop loop = TuningLoop::kPosition;
  /// Called after each objective evaluation (from the calling thread); may be empty.
  std::function<void(const TuningProgress&)> progress;
  /// @throws std::invalid_argument naming the option and the rule.
  void Validate() const;
};

/// How far below its floor a margin may end and still count as met: COBYLA's constraint
/// tolerance, in dB and deg.
inline constexpr double kMarginToleranceDbOrDeg = 1e-3;

/// One gain of the tuned controller, by its scenario key.
struct TunedGain {
  std::string key;   ///< "kp_v_per_m", "force_ki_v_per_n_s"
  std::string unit;  ///< "V/m"
  double start, tuned;
  bool searched;  ///< false: kept from the start (the PID's velocity feedforward)
};

/// The margins of the loop on one model, and its closed loop's least damped pole (a lightly
/// damped hydraulic resonance the margins can pass: its gain crossovers keep their phase).
struct ModelMargins {
  std::string label;
  double gain_margin_db, phase_crossover_rad_s, phase_margin_deg, gain_crossover_rad_s;
  double delay_margin_s;  ///< the smallest added delay that destabilizes; infinite: none
  bool closed_loop_stable;
  double least_damping_ratio;  ///< of the closed loop's poles; 1 when all are real
  double least_damped_rad_s;   ///< that pole's natural frequency; NaN when all are real
  /// The loop gain's peak about that frequency (dB) when the pole is lightly damped (below
  /// kLightDampingRatio; NaN otherwise): above 0 dB the resonance lifts the loop over its
  /// crossover there.
  double least_damped_loop_peak_db;
};

/// The closed loop's (unity feedback of `loop`) least damped complex pole: its damping ratio and
/// natural frequency (1 and NaN when every pole is real), and, when it is lightly damped, the
/// loop gain's peak about it in dB (NaN otherwise).
struct LeastDampedPole {
  double damping_ratio = 1.0;
  double natural_rad_s = std::numeric_limits<double>::quiet_NaN();
  double loop_peak_db = std::numeric_limits<double>::quiet_NaN();
};
LeastDampedPole LeastDampedPoleOf(const TransferFunction& loop);

/// Below this damping ratio a closed-loop pole rings: its swing decays by less than half per
/// period (e^(-2 pi 0.1) = 0.53). tune warns of one whose resonance lifts the loop above 0 dB.
inline constexpr double kLightDampingRatio = 0.1;

/// One run of the simulation check that did not come to rest: it stopped, or it ends in a
/// sustained oscillation wider than the settling band (2 % of the run's travel) or inside it.
struct CheckFinding {
  enum class Run { kStep, kPressStroke };  ///< the scenario's step, the press stroke
  enum class Kind { kStopped, kOscillating, kLimitCycle };
  Run run = Run::kStep;
  Kind kind = Kind::kStopped;
  double amplitude_m = 0.0, frequency_hz = 0.0;  ///< of an oscillation
  std::string stop_reason;                       ///< kStopped: the SimulationError's message
};

/// The check's verdict: passed (with a limit cycle inside the band, or none), or failed by an
/// oscillation (or a stop) of the tuned gains' runs or of the raised gains'.
enum class CheckVerdict { kNoOscillation, kLimitCycle, kTunedGainsFail, kRaisedGainsFail };

/// The nonlinear loop checked by simulation (position loop, margins met): the tuned gains, and
/// every gain times raise_factor = 10^(floor / 40 dB) (half the gain-margin floor), on the step
/// (when the reference is one) and the press stroke, each held 1 s at its end.
struct SimulationCheck {
  bool ran = false;       ///< false: the force loop, or margins not met
  bool step_run = false;  ///< the scenario's step among the runs
  double raise_factor = 1.0, min_gain_margin_db = 0.0;
  bool raised_fits = true;  ///< false: the firmware cannot store the raised gains, not run
  CheckVerdict verdict = CheckVerdict::kNoOscillation;
  std::vector<CheckFinding> tuned, raised;  ///< per run, in run order; raised: when run
  /// The failing findings' widest oscillation is within two steps of the position ADC
  /// (adc_step_m, [sensor] adc_bits over stroke_m): its quantization's limit cycle.
  bool quantization_limit_cycle = false;
  double adc_step_m = 0.0, stroke_m = 0.0;
  int adc_bits = 0;
  bool passed() const {
    return verdict == CheckVerdict::kNoOscillation || verdict == CheckVerdict::kLimitCycle;
  }
};

/// The law whose gains were searched: the position loop's PD or PID, the force loop's PI.
enum class TunedLaw { kPd, kPid, kPi };
/// "pd", "pid", "pi".
std::string ToString(TunedLaw law);

/// How COBYLA's search ended (NLopt's result, or the exception it threw).
enum class SearchStatus {
  kConvergedStep,       ///< the step fell below its relative tolerance (XTOL_REACHED)
  kConvergedObjective,  ///< NLopt's SUCCESS, FTOL_REACHED or STOPVAL_REACHED
  kEvaluationLimit,     ///< max_evaluations reached (MAXEVAL_REACHED)
  kRoundoffLimited,     ///< no further progress in floating point (nlopt::roundoff_limited)
  kFailed,              ///< NLopt threw another error: its text is in `search_error`
};
/// "converged_step", "converged_objective", "evaluation_limit", "roundoff_limited", "failed".
std::string ToString(SearchStatus status);

struct TuningResult {
  TuningLoop loop = TuningLoop::kPosition;
  TunedLaw controller = TunedLaw::kPd;
  std::string kind;  ///< the tuned scenario's [controller] kind
  std::vector<TunedGain> gains;
  /// The position loop's gains (Ki = 0 for pd); NaN for the force loop, whose are in `gains`.
  double kp_v_per_m, ki_v_per_m_s, kd_v_s_per_m;
  double initial_kp, initial_ki, initial_kd;  ///< the starting design
  /// The PID's velocity feedforward, kept from the start (0 for pd, which has none).
  double velocity_feedforward_v_s_per_m;
  /// The base with the tuned controller, every other key of the base's [controller] kept (its
  /// firmware, timing, output limit, a press cycle's setpoints): what --out writes.
  Scenario tuned;
  double objective, initial_objective;  ///< sum of the ITAEs, each over its start's
  /// The smallest margins over the models and where they are read; a margin is infinite (its
  /// frequency NaN) when the loop has no crossover of that kind.
  double gain_margin_db, phase_crossover_rad_s, phase_margin_deg, gain_crossover_rad_s;
  double delay_margin_s;  ///< the smallest over the models, s
  /// The controller's sample period: the margins are the sampled loop's, exactly in z; 0 for a
  /// continuous controller, whose margins are C(s) G(s)'s.
  double sample_period_s;
  bool closed_loop_stable;           ///< on every model
  std::vector<ModelMargins> models;  ///< the tuned (or last) gains on each model
  /// What the simulation check ran and found; a failed check makes the result infeasible.
  SimulationCheck simulation_check;
  /// Stable with both margins at or above their floors (to kMarginToleranceDbOrDeg) on every
  /// model, and the simulation check passed. When false, the gains are the search's last point,
  /// not a design.
  bool feasible;
  /// Each failed margin constraint, value and floor; empty when they hold (a failed simulation
  /// check is in simulation_check: report/tuning_text.h words both).
  std::string infeasibility;
  int evaluations;
  int max_evaluations;  ///< the limit it was given
  SearchStatus search_status = SearchStatus::kFailed;
  std::string search_error;  ///< kRoundoffLimited, kFailed: NLopt's message
  /// The search's last point lay outside a floor or scored worse than the best point within
  /// them, which is kept instead.
  bool kept_best_within_floors = false;
  std::vector<std::string> notes;  ///< what the tuning chose beyond the search, each said once
};

/// Tunes the scenario's loop; see the file comment. For a sampled controller the margins are the
/// sampled loop's, exactly in z (SampledLoopTransfer): its difference equation with the
/// derivative filter, the delay line's z^-d and each LoopModel G behind the hold, discretized at
/// the sample period; for a continuous one those of C(s) G(s). With firmware = true the gains
/// are searched within the firmware's formats and the margins read with the gains as it stores
/// them.
/// @throws std::invalid_argument for options outside their rules, a controller the loop cannot
///         tune (naming its kind), or a starting design whose run fails.
TuningResult Tune(const Scenario& base, const TuningOptions& o);

struct LoopCheck {
  TransferFunction loop{Polynomial({0.0}), Polynomial({1.0})};  ///< C G, in z when sampled
  Margins margins;
  bool closed_loop_stable = false;
};
/// The position loop on the paper's plant at rest (its one model) for the gains: the loop, its
/// margins and the stability of its unity-feedback closed loop.
LoopCheck CheckLoop(const Scenario& base, double kp, double ki, double kd);

}  // namespace hydroservo
