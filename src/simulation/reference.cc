#include "simulation/reference.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace hydroservo {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

Reference Reference::Step(const StepShape& s) {
  Reference r;
  r.kind_ = Kind::kStep;
  r.shape_ = s;
  r.segments_ = {{-std::numeric_limits<double>::infinity(), s.initial, 0, 0},
                 {s.time_s, s.final, 0, 0}};
  r.step_target_ = s.final;
  r.breakpoints_s_ = {s.time_s};
  return r;
}

Reference Reference::Ramp(const RampShape& s) {
  Reference r;
  r.shape_ = s;
  r.step_target_ = kNaN;
  r.segments_ = {{-std::numeric_limits<double>::infinity(), s.initial, 0, 0},
                 {s.start_s, s.initial, s.rate_per_s, 0}};
  r.breakpoints_s_ = {s.start_s};
  if (s.rate_per_s != 0.0) {
    const double duration_s = (s.final - s.initial) / s.rate_per_s;
    if (duration_s > 0.0) {
      r.segments_.push_back({s.start_s + duration_s, s.final, 0, 0});
      r.breakpoints_s_.push_back(s.start_s + duration_s);
    }
  }
  return r;
}

Reference Reference::Sine(const SineShape& s) {
  // sin(x) = cos(x - pi/2): the sine starts from its offset.
  Reference r =
      Multisine({s.offset, {{s.amplitude, s.frequency_hz, -0.5 * std::numbers::pi}}, s.start_s});
  r.shape_ = s;
  return r;
}

Reference Reference::Multisine(const MultisineShape& s) {
  Reference r;
  r.kind_ = Kind::kMultisine;
  r.shape_ = s;
  r.multisine_ = s;
  r.step_target_ = kNaN;
  r.breakpoints_s_ = {s.start_s};
  return r;
}

Reference Reference::Chirp(const ChirpShape& s) {
  Reference r;
  r.kind_ = Kind::kChirp;
  r.shape_ = s;
  r.chirp_ = s;
  r.step_target_ = kNaN;
  r.breakpoints_s_ = {s.start_s, s.start_s + s.duration_s};
  return r;
}

Reference Reference::PressStroke(const PressStrokeShape& s) {
  Reference r;
  r.shape_ = s;
  r.step_target_ = kNaN;
  double t = 0.0;
  double x = s.start;
  r.segments_.push_back({-std::numeric_limits<double>::infinity(), x, 0, 0});
  auto hold = [&](double duration_s) { t += duration_s; };
  // A rest-to-rest move of `distance` (signed) at cruise `speed` with acceleration limit.
  auto move = [&](double distance, double speed) {
    const double dir = distance >= 0 ? 1.0 : -1.0;
    const double d = std::abs(distance);
    const double a = s.acceleration_per_s2;
    // Triangular profile when the cruise speed cannot be reached within the distance.
    const double v = std::min(speed, std::sqrt(d * a));
    const double t_acc = v / a;
    const double t_cruise = (d - v * t_acc) / v;
    r.segments_.push_back({t, x, 0, dir * a});
    r.segments_.push_back({t + t_acc, x + dir * 0.5 * v * t_acc, dir * v, 0});
    r.segments_.push_back(
        {t + t_acc + t_cruise, x + dir * (d - 0.5 * v * t_acc), dir * v, -dir * a});
    t += 2 * t_acc + t_cruise;
    x += dir * d;
    r.segments_.push_back({t, x, 0, 0});
  };
  hold(s.rest_s);
  move(s.approach_distance, s.approach_speed_per_s);
  move(s.press_distance, s.press_speed_per_s);
  hold(s.dwell_s);
  move(-(s.approach_distance + s.press_distance), s.return_speed_per_s);
  for (std::size_t i = 1; i < r.segments_.size(); ++i)
    r.breakpoints_s_.push_back(r.segments_[i].t0);
  return r;
}

double Reference::RawDerivative(double t_s, int order) const {
  if (kind_ == Kind::kMultisine) {
    if (t_s < multisine_.start_s) return 0.0;
    const double tau = t_s - multisine_.start_s;
    double v = 0.0;
    for (const Tone& tone : multisine_.tones) {
      const double w = 2.0 * std::numbers::pi * tone.frequency_hz;
      v += order == 1 ? -tone.amplitude * w * std::sin(w * tau + tone.phase_rad)
                      : -tone.amplitude * w * w * std::cos(w * tau + tone.phase_rad);
    }
    return v;
  }
  if (kind_ == Kind::kChirp) {  // central differences of the exact value
    const double h = 1e-5;
    if (order == 1) return (RawValue(t_s + h) - RawValue(t_s - h)) / (2 * h);
    return (RawValue(t_s + h) - 2 * RawValue(t_s) + RawValue(t_s - h)) / (h * h);
  }
  auto it = std::find_if(segments_.rbegin(), segments_.rend(),
                         [t_s](const Segment& s) { return t_s >= s.t0; });
  const Segment& seg = it == segments_.rend() ? segments_.front() : *it;
  if (std::isinf(seg.t0)) return 0.0;
  return order == 1 ? seg.v0 + seg.a * (t_s - seg.t0) : seg.a;
}

ValueRange Reference::Range(double t_end_s) const {
  ValueRange r{Value(0.0), 0.0, Value(0.0), 0.0};
  const auto visit = [&](double t) {
    if (!(t >= 0.0 && t <= t_end_s)) return;
    const double v = Value(t);
    if (v < r.low) r.low = v, r.low_at_s = t;
    if (v > r.high) r.high = v, r.high_at_s = t;
  };
  // In time order, so that an extreme held to the end is named where it is first reached.
  if (kind_ == Kind::kMultisine || kind_ == Kind::kChirp) {
    double top_hz = kind_ == Kind::kChirp ? std::max(chirp_.start_hz, chirp_.end_hz) : 0.0;
    for (const Tone& tone : multisine_.tones) top_hz = std::max(top_hz, tone.frequency_hz);
    const double dt_s = 1.0 / (64.0 * std::max(top_hz, 1e-3));
    const double n = std::min(std::ceil(t_end_s / dt_s), 1e7);
    for (double i = 0; i <= n; ++i) visit(i * t_end_s / n);
    return r;  // the last visit is t_end_s
  }
  for (std::size_t i = 0; i < segments_.size(); ++i) {
    const Segment& seg = segments_[i];
    if (std::isinf(seg.t0)) continue;
    visit(seg.t0);
    const bool last = i + 1 == segments_.size();
    const double end_s = last ? t_end_s : segments_[i + 1].t0;
    if (seg.a != 0.0) {  // the vertex, where the rate is zero, if it lies inside the segment
      const double vertex_s = seg.t0 - seg.v0 / seg.a;
      if (vertex_s > seg.t0 && vertex_s < end_s) visit(vertex_s);
    }
    if (!last) visit(std::nextafter(end_s, seg.t0));  // the segment's own end value
  }
  visit(t_end_s);
  return r;
}

Reference Reference::Scaled(double k) const {
  Reference r = *this;
  r.scale_ *= k;
  return r;
}

double Reference::RawValue(double t_s) const {
  if (kind_ == Kind::kMultisine) {
    const double tau = std::max(0.0, t_s - multisine_.start_s);
    double v = multisine_.offset;
    for (const Tone& tone : multisine_.tones)
      v += tone.amplitude *
           std::cos(2.0 * std::numbers::pi * tone.frequency_hz * tau + tone.phase_rad);
    return v;
  }
  if (kind_ == Kind::kChirp) {
    const ChirpShape& c = chirp_;
    const double tau = std::clamp(t_s - c.start_s, 0.0, c.duration_s);
    const double cycles =
        c.start_hz * tau + 0.5 * (c.end_hz - c.start_hz) * tau * tau / c.duration_s;
    return c.offset + c.amplitude * std::cos(2.0 * std::numbers::pi * cycles);
  }
  // The last segment that has started; segments are few, so a linear search from the back.
  auto it = std::find_if(segments_.rbegin(), segments_.rend(),
                         [t_s](const Segment& s) { return t_s >= s.t0; });
  const Segment& seg = it == segments_.rend() ? segments_.front() : *it;
  if (std::isinf(seg.t0)) return seg.x0;
  const double dt = t_s - seg.t0;
  return seg.x0 + seg.v0 * dt + 0.5 * seg.a * dt * dt;
}

}  // namespace hydroservo
