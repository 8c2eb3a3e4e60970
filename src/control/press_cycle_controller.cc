#include "control/press_cycle_controller.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include <fmt/format.h>

#include "control/continuous_pd.h"
#include "control/microcontroller_pd.h"
#include "control/option_checks.h"
#include "model/signal_names.h"

namespace hydroservo {
namespace {

// The time constant (s) a bumpless transfer term fades with when the new loop has no integral of
// its own to carry it: long against a sample, short against the return stroke.
constexpr double kTransferFadeS = 0.05;

void RequireInStroke(const char* key, double v, double half_stroke_m) {
  if (!(std::abs(v) < half_stroke_m))
    throw std::invalid_argument(
        fmt::format("controller {0} = {1:g} must lie inside the stroke (-{2:g}, {2:g}) m", key, v,
                    half_stroke_m));
}

// The PID of control_law.h with the given gains and the clamping anti-windup.
LawOptions Pid(double kp, double ki, double kd, double limit_v) {
  LawOptions o;
  o.kind = LawKind::kPid;
  o.kp_v_per_m = kp;
  o.ki_v_per_m_s = ki;
  o.kd_v_s_per_m = kd;
  o.output_limit_v = limit_v;
  o.anti_windup = AntiWindup::kClamping;
  return o;
}

// The command SampleLaw gives for `in` with no integral (the proportional and derivative terms).
double WithoutIntegral(const LawOptions& o, const LawInput& in) {
  return o.kp_v_per_m * (in.reference_m - in.position_m) - o.kd_v_s_per_m * in.velocity_m_s;
}

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The Cycle's states, in Load's order.
std::size_t DeclareCycle(DiscreteStateLayout& layout) {
  const std::size_t first = layout.Declare("press_mode", "1", 0.0);  // PressMode::kApproach
  layout.Declare("measured_force_n", "N", 0.0);
  layout.Declare("previous_command_v", "V", 0.0);
  layout.Declare("dwell_start_s", "s", kNaN);
  layout.Declare("return_start_s", "s", 0.0);
  layout.Declare("return_start_m", "m", 0.0);
  layout.Declare("pid_integral_v", "V", 0.0);
  return first;
}

}  // namespace

void PressCycleOptions::Validate() const {
  ContinuousPdOptions{kp_v_per_m, kd_v_s_per_m, output_limit_v}.Validate();
  SampleTiming::Validate();
  RequireNonNegative("ki_v_per_m_s", ki_v_per_m_s);
  RequirePositive("force_kp_v_per_n", force_kp_v_per_n);
  RequireNonNegative("force_ki_v_per_n_s", force_ki_v_per_n_s);
  RequirePositive("press_force_n", press_force_n);
  RequirePositive("contact_force_n", contact_force_n);
  if (!(contact_force_n < press_force_n))
    throw std::invalid_argument(fmt::format(
        "controller contact_force_n = {:g} must be below press_force_n = {:g}: the press starts "
        "on the way up to the setpoint",
        contact_force_n, press_force_n));
  RequireNonNegative("dwell_s", dwell_s);
  RequirePositive("dwell_band_n", dwell_band_n);
  RequireFinite("press_position_m", press_position_m);
  RequireFinite("return_position_m", return_position_m);
  RequirePositive("return_speed_m_s", return_speed_m_s);
  RequireNonNegative("decompression_s", decompression_s);
  RequireNonNegative("decompression_rate_n_per_s", decompression_rate_n_per_s);
  if (decompression_s > 0.0 && decompression_rate_n_per_s > 0.0)
    throw std::invalid_argument(fmt::format(
        "controller decompression_s = {:g} and decompression_rate_n_per_s = {:g} are two forms "
        "of one ramp: give one (the other 0)",
        decompression_s, decompression_rate_n_per_s));
}

PressCycleController::PressCycleController(const PressCycleOptions& o,
                                           const PotentiometerOptions& position_sensor,
                                           const PressureTransducerOptions& pressure_sensors,
                                           const PlantRanges& ranges, const PistonAreas& areas,
                                           const Plant& plant)
    : o_((o.Validate(), o)),  // before the members built from it (a negative delay line)
      areas_(areas),
      position_sensor_(position_sensor, ranges.half_stroke_m),
      pressure_sensor_(pressure_sensors, ranges.supply_pressure_pa),
      position_noise_(layout().DeclareNoise(std::mt19937_64(position_sensor.seed))),
      cap_noise_(layout().DeclareNoise(TransducerNoise(pressure_sensors.seed, 0))),
      rod_noise_(layout().DeclareNoise(TransducerNoise(pressure_sensors.seed, 1))),
      position_law_(Pid(o.kp_v_per_m, o.ki_v_per_m_s, o.kd_v_s_per_m, o.output_limit_v)),
      force_law_(Pid(o.force_kp_v_per_n, o.force_ki_v_per_n_s, 0.0, o.output_limit_v)),
      cycle_(DeclareCycle(layout())),
      velocity_(o.sample_period_s, o.derivative_filter_time_constant_s, layout()),
      delay_(o.delay_samples, layout()),
      pwm_step_v_(PwmStepVolts(o.dac_bits, o.output_limit_v)),
      position_(RequireSignal(plant, signal_name::kPositionM, "controller kind press_cycle")),
      cap_pressure_(plant.SignalIndex(signal_name::kCapPressurePa)),
      rod_pressure_(plant.SignalIndex(signal_name::kRodPressurePa)),
      transfer_fade_(o.ki_v_per_m_s > 0.0 ? 1.0 : std::exp(-o.sample_period_s / kTransferFadeS)) {
  if (cap_pressure_ < 0 || rod_pressure_ < 0)
    throw std::invalid_argument(fmt::format(
        "controller kind press_cycle estimates the piston force from the chamber pressures "
        "cap_pressure_pa and rod_pressure_pa, which the {} plant lacks: it needs [plant] kind = "
        "\"two_chamber\"",
        plant.kind()));
  RequireInStroke("press_position_m", o.press_position_m, ranges.half_stroke_m);
  RequireInStroke("return_position_m", o.return_position_m, ranges.half_stroke_m);
  // A1 P_s is the most the cylinder pushes with the rod chamber at tank and no leakage: a setpoint
  // at or above it would stall on the workpiece and never start its dwell.
  const double stall_n = areas.cap_m2 * ranges.supply_pressure_pa;
  if (!(o.press_force_n < stall_n))
    throw std::invalid_argument(fmt::format(
        "controller press_force_n = {:g} N must be below the cylinder's stall force A1 P_s = "
        "{:g} N (hydroservo params shows what the leakage lets it reach)",
        o.press_force_n, stall_n));
  if (!(areas.cap_m2 > 0.0) || !(areas.rod_side_m2 >= 0.0))
    throw std::invalid_argument(fmt::format(
        "press_cycle needs piston areas A1 > 0 and A2 >= 0; the plant gives {:g} and {:g} m^2",
        areas.cap_m2, areas.rod_side_m2));
}

PressCycleController::Cycle PressCycleController::Load(const DiscreteState& x) const {
  const double* v = x.values.data() + cycle_;
  return {static_cast<PressMode>(static_cast<int>(v[0])),
          v[1],
          v[2],
          std::isnan(v[3]) ? std::nullopt : std::optional(v[3]),
          v[4],
          v[5],
          {v[6]}};
}

void PressCycleController::Store(const Cycle& c, DiscreteState& x) const {
  double* v = x.values.data() + cycle_;
  v[0] = static_cast<double>(static_cast<int>(c.mode));
  v[1] = c.force_n;
  v[2] = c.previous_command_v;
  v[3] = c.dwell_start_s.value_or(kNaN);
  v[4] = c.return_start_s;
  v[5] = c.return_start_m;
  v[6] = c.integral.integral_v;
}

LawInput PressCycleController::PositionInput(const Cycle& c, double t_s, const ReferenceSample& r,
                                             double x_m, double v_m_s) const {
  if (c.mode != PressMode::kReturn) return {r.value, r.rate, r.acceleration, x_m, v_m_s, 0.0};
  // The return ramp, from where the press ended to return_position_m.
  const double distance_m = o_.return_position_m - c.return_start_m;
  const double travelled_m = o_.return_speed_m_s * (t_s - c.return_start_s);
  if (travelled_m >= std::abs(distance_m)) return {o_.return_position_m, 0.0, 0.0, x_m, v_m_s, 0.0};
  const double direction = distance_m >= 0.0 ? 1.0 : -1.0;
  return {c.return_start_m + direction * travelled_m,
          direction * o_.return_speed_m_s,
          0.0,
          x_m,
          v_m_s,
          0.0};
}

LawInput PressCycleController::ForceInput(const Cycle& c, double t_s) const {
  // The PID law on (setpoint, measured force) in place of (reference, position).
  if (c.mode != PressMode::kDecompress) return {o_.press_force_n, 0.0, 0.0, c.force_n, 0.0, 0.0};
  const double left = std::max(0.0, 1.0 - (t_s - c.return_start_s) / o_.DecompressionS());
  return {o_.press_force_n * left, 0.0, 0.0, c.force_n, 0.0, 0.0};
}

void PressCycleController::StartReturn(Cycle& c, double t_s, double x_m, double v_m_s,
                                       const ReferenceSample& r) const {
  c.mode = PressMode::kReturn;
  c.return_start_s = t_s;
  c.return_start_m = x_m;
  c.integral.integral_v =
      c.previous_command_v - WithoutIntegral(position_law_, PositionInput(c, t_s, r, x_m, v_m_s));
}

void PressCycleController::Advance(Cycle& c, double t_s, double x_m, double v_m_s,
                                   const ReferenceSample& r) const {
  // Each switch sets the new mode's integral so that its command now equals the last one.
  if (c.mode == PressMode::kApproach &&
      (c.force_n >= o_.contact_force_n || x_m >= o_.press_position_m)) {
    c.mode = PressMode::kPress;
    c.integral.integral_v = c.previous_command_v - WithoutIntegral(force_law_, ForceInput(c, t_s));
  }
  if (c.mode == PressMode::kPress && std::abs(c.force_n - o_.press_force_n) <= o_.dwell_band_n) {
    c.mode = PressMode::kDwell;  // the same force loop, timed from here
    c.dwell_start_s = t_s;
  }
  // Half a sample of margin: t_s is k T, so a dwell of n T ends at exactly n samples.
  if (c.mode == PressMode::kDwell &&
      t_s - *c.dwell_start_s >= o_.dwell_s - 0.5 * o_.sample_period_s) {
    if (o_.DecompressionS() > 0.0) {
      // The same force loop on a falling setpoint: no transfer at the switch.
      c.mode = PressMode::kDecompress;
      c.return_start_s = t_s;
    } else {
      StartReturn(c, t_s, x_m, v_m_s, r);
    }
  }
  if (c.mode == PressMode::kDecompress &&
      t_s - c.return_start_s >= o_.DecompressionS() - 0.5 * o_.sample_period_s)
    StartReturn(c, t_s, x_m, v_m_s, r);
}

double PressCycleController::Sample(long k, const ReferenceSample& r, const PlantSignals& y,
                                    DiscreteState& x) const {
  const double t_s = static_cast<double>(k) * o_.sample_period_s;
  Cycle c = Load(x);
  const double x_m = position_sensor_.Measure(y(position_), x.noise[position_noise_]);
  const double cap_pa = pressure_sensor_.Measure(y(cap_pressure_), x.noise[cap_noise_]);
  const double rod_pa = pressure_sensor_.Measure(y(rod_pressure_), x.noise[rod_noise_]);
  c.force_n = areas_.cap_m2 * cap_pa - areas_.rod_side_m2 * rod_pa;
  const double v_m_s = velocity_.Update(x, x_m);
  Advance(c, t_s, x_m, v_m_s, r);
  const bool positioning = c.mode == PressMode::kApproach || c.mode == PressMode::kReturn;
  const double u_v =
      positioning
          ? SampleLaw(position_law_, nullptr, c.integral, PositionInput(c, t_s, r, x_m, v_m_s),
                      o_.sample_period_s)
          : SampleLaw(force_law_, nullptr, c.integral, ForceInput(c, t_s), o_.sample_period_s);
  c.previous_command_v = u_v;
  if (positioning) c.integral.integral_v *= transfer_fade_;
  Store(c, x);
  return delay_.Push(x, QuantizeVolts(o_.output_limit_v, pwm_step_v_, u_v));
}

}  // namespace hydroservo
