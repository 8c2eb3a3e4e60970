#pragma once
// Reference trajectories: step, ramp, sine and the press stroke. A reference is a value of time in
// one unit (metres for a position reference, volts for an open-loop command).

#include <string>
#include <variant>
#include <vector>

namespace hydroservo {

struct StepShape {
  double initial = 0.0;
  double final = 0.0;
  double time_s = 0.0;
};

struct RampShape {
  double initial = 0.0;
  double rate_per_s = 0.0;  ///< slope, unit per second
  double start_s = 0.0;
  double final = 0.0;  ///< the ramp stops here
};

struct SineShape {
  double offset = 0.0;
  double amplitude = 0.0;
  double frequency_hz = 1.0;
  double start_s = 0.0;  ///< the sine starts from its offset at this time
};

/// A sum of cosines, offset + sum_i a_i cos(2 pi f_i (t - start) + phi_i), from start_s on
/// (offset + sum_i a_i cos(phi_i) before).
struct Tone {
  double amplitude = 0.0;
  double frequency_hz = 1.0;
  double phase_rad = 0.0;
};
struct MultisineShape {
  double offset = 0.0;
  std::vector<Tone> tones;
  double start_s = 0.0;
};

/// Linear frequency sweep: offset + amplitude cos(2 pi (f0 tau + (f1 - f0) tau^2 / (2 D))),
/// tau = t - start_s clamped to [0, D]: held at its start value before and its end value after.
struct ChirpShape {
  double offset = 0.0;
  double amplitude = 0.0;
  double start_hz = 1.0;
  double end_hz = 6.0;
  double duration_s = 20.0;
  double start_s = 0.0;
};

/// Press stroke: rest at start, approach, press, dwell, return. Each move is a trapezoidal
/// velocity profile that starts and ends at rest and is limited by acceleration_per_s2.
struct PressStrokeShape {
  double start = -0.075;  ///< position at rest, 75 mm before mid-stroke
  double rest_s = 0.1;
  double approach_distance = 0.05;  ///< travelled at approach_speed
  double approach_speed_per_s = 0.1;
  double press_distance = 0.10;  ///< travelled at press_speed; approach + press = 150 mm
  double press_speed_per_s = 0.03;
  double dwell_s = 0.2;
  double return_speed_per_s = 0.1;
  double acceleration_per_s2 = 2.0;
};

/// The least and greatest value of a reference over a time span, and when they occur.
struct ValueRange {
  double low, low_at_s;
  double high, high_at_s;
};

/// A reference as constant-acceleration segments, evaluated exactly at any time.
class Reference {
 public:
  /// The shape it was made from (a sine as its SineShape), for writing it back to a file.
  using Shape =
      std::variant<StepShape, RampShape, SineShape, MultisineShape, ChirpShape, PressStrokeShape>;

  static Reference Step(const StepShape& s);
  static Reference Ramp(const RampShape& s);
  static Reference Sine(const SineShape& s);
  static Reference Multisine(const MultisineShape& s);
  static Reference Chirp(const ChirpShape& s);
  static Reference PressStroke(const PressStrokeShape& s);

  double Value(double t_s) const { return scale_ * RawValue(t_s); }
  /// dr/dt and d2r/dt2 (zero across a step's jump), for feedforward.
  double Rate(double t_s) const { return scale_ * RawDerivative(t_s, 1); }
  double Acceleration(double t_s) const { return scale_ * RawDerivative(t_s, 2); }
  /// The same shape times k (a position reference made from a command in volts, say).
  Reference Scaled(double k) const;
  /// Its range over [0, t_end_s]: exact for steps, ramps and press strokes (segment ends and
  /// vertices); for sums of tones and chirps the extremes of a grid of 64 points per period of
  /// the highest frequency, within 0.12 % of the amplitude of the true extremes.
  ValueRange Range(double t_end_s) const;
  /// Final value of a step (the target), NaN for other shapes.
  double StepTarget() const { return scale_ * step_target_; }
  bool is_step() const { return kind_ == Kind::kStep; }
  const Shape& shape() const { return shape_; }
  /// The factor Scaled() applied to the shape (1 unless scaled).
  double scale() const { return scale_; }
  /// Times where the reference or one of its derivatives jumps: the integrator stops there.
  const std::vector<double>& breakpoints_s() const { return breakpoints_s_; }

 private:
  enum class Kind { kPiecewise, kStep, kMultisine, kChirp };
  struct Segment {  // x(t) = x0 + v0 (t - t0) + a (t - t0)^2 / 2 for t >= t0
    double t0, x0, v0, a;
  };
  double RawValue(double t_s) const;
  double RawDerivative(double t_s, int order) const;

  Kind kind_ = Kind::kPiecewise;
  Shape shape_;
  double scale_ = 1.0;
  std::vector<Segment> segments_;
  MultisineShape multisine_;
  ChirpShape chirp_;
  double step_target_;
  std::vector<double> breakpoints_s_;
};

}  // namespace hydroservo
