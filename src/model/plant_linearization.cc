#include "model/plant_linearization.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>

#include <Eigen/LU>

#include "model/plant_jacobian.h"
#include "model/signal_names.h"

namespace hydroservo {
namespace {

// An edge's kink shows as a gain that changes by more than this between the two sides.
constexpr double kOneSidedShare = 0.05;
// The frequency the two sides' gains are compared at: well below the valve and the hydraulics,
// where the gain is the velocity (or static) gain a user tunes with.
constexpr double kProbeFrequencyRadS = 1.0;
// The transfer function must reproduce C (jwI - A)^-1 B to this share at every check frequency.
constexpr double kConversionShare = 1e-6;
// A pole below this share of the fastest pole's magnitude is an integrator to rounding.
constexpr double kIntegratorShare = 1e-12;

// The model a controller is designed and checked on: the friction's smoothing taken out.
StateSpace ModelAt(const Plant& plant, const StateVector& x, double command_v, int position) {
  PlantJacobian j = plant.Linearize(0.0, x, command_v);
  plant.RemoveFrictionSmoothing(j, x);
  const auto n = j.a.rows();
  StateSpace s;
  s.a = j.a;
  s.b = j.b;
  s.c = Eigen::MatrixXd::Zero(1, n);
  s.c(0, position) = 1.0;
  s.d = Eigen::MatrixXd::Zero(1, 1);
  return s;
}

Complex Response(const StateSpace& s, double w_rad_s) {
  const auto n = s.a.rows();
  const Eigen::MatrixXcd m =
      Complex(0.0, w_rad_s) * Eigen::MatrixXcd::Identity(n, n) - s.a.cast<Complex>();
  const Eigen::VectorXcd v = m.partialPivLu().solve(s.b.cast<Complex>());
  return (s.c.cast<Complex>() * v)(0) + s.d(0, 0);
}

// The states' tolerances: the scale each state's deviations are compared on.
Eigen::VectorXd StateScales(const Plant& plant, Eigen::Index n) {
  Eigen::VectorXd t(n);
  for (Eigen::Index i = 0; i < n; ++i)
    t(i) = plant.states()[static_cast<std::size_t>(i)].default_absolute_tolerance;
  return t;
}

// The states scaled by their tolerances t (x = T z), so that the characteristic polynomials are
// taken of a matrix whose entries are comparable.
TransferFunction ToTransferFunctionScaled(const Eigen::VectorXd& t, const StateSpace& s) {
  StateSpace z = s;
  z.a = t.cwiseInverse().asDiagonal() * s.a * t.asDiagonal();
  z.b = t.cwiseInverse().asDiagonal() * s.b;
  z.c = s.c * t.asDiagonal();
  const TransferFunction g = ToTransferFunction(z);
  // A free integrator (the piston's position with no spring) comes out of the eigenvalues as a
  // pole of rounding size, which would print as a finite DC gain of 1e13 m/V: a pole that many
  // orders below the fastest is taken as the integrator it is.
  std::vector<Complex> poles = g.Poles();
  double fastest = 0.0;
  for (const Complex& p : poles) fastest = std::max(fastest, std::abs(p));
  for (Complex& p : poles)
    if (std::abs(p) <= kIntegratorShare * fastest) p = 0.0;
  return TransferFunction(g.num(), Polynomial::FromRoots(poles, g.den().leading()));
}

void CheckConversion(const StateSpace& s, const TransferFunction& g) {
  std::vector<double> w_rad_s{kProbeFrequencyRadS};
  for (const Complex& p : g.Poles())
    if (std::abs(p) > 0.0) w_rad_s.push_back(std::abs(p));
  for (double w : w_rad_s) {
    const Complex exact = Response(s, w), tf = g.FrequencyResponse(w);
    if (!(std::abs(tf - exact) <= kConversionShare * std::abs(exact)))
      throw std::runtime_error(fmt::format(
          "the linearization's transfer function disagrees with its state space at {:g} rad/s "
          "({:g} against {:g} per V): digits were lost to the states' spread of scales, so it is "
          "not printed",
          w, std::abs(tf), std::abs(exact)));
  }
}

// The spool probed 1 % of its stroke to either side of the point, the other states held: a
// spool excursion any command step makes, so a kink closer than that changes the model the user
// gets.
constexpr double kKinkProbeStrokeShare = 0.01;
// One-sided derivatives at a kink: a probe this close sees each side's slope to rounding.
constexpr double kSlopeProbeStrokeShare = 1e-9;

struct Sides {
  StateSpace above, below;
  double gain_above = 0.0, gain_below = 0.0;  ///< |G| at kProbeFrequencyRadS, m/V
};

Sides ProbeSpool(const Plant& plant, const SteadyMotion& point, int position, int spool,
                 double stroke_share) {
  const auto slot = static_cast<std::size_t>(spool);
  const double delta_m = stroke_share * plant.ranges().max_spool_position_m;
  StateVector above = point.x, below = point.x;
  above[slot] += delta_m;
  below[slot] -= delta_m;
  Sides s{ModelAt(plant, above, point.command_v, position),
          ModelAt(plant, below, point.command_v, position)};
  s.gain_above = std::abs(Response(s.above, kProbeFrequencyRadS));
  s.gain_below = std::abs(Response(s.below, kProbeFrequencyRadS));
  return s;
}

bool Near(double a, double b) { return std::abs(a - b) <= kOneSidedShare * std::max(a, b); }

}  // namespace

PlantLinearization LinearizePlant(const Plant& plant, const SteadyMotion& point) {
  const int position = plant.StateIndex(signal_name::kPositionM);
  if (position < 0)
    throw std::invalid_argument(fmt::format("the {} plant has no position_m state", plant.kind()));
  PlantLinearization lin;
  lin.point = point;
  lin.model = ModelAt(plant, point.x, point.command_v, position);
  if (const int spool = plant.StateIndex(signal_name::kSpoolPositionM); spool >= 0) {
    const Sides sides = ProbeSpool(plant, point, position, spool, kKinkProbeStrokeShare);
    const double g_point = std::abs(Response(lin.model, kProbeFrequencyRadS));
    if (!Near(sides.gain_above, sides.gain_below)) {
      const bool uses_above =
          std::abs(g_point - sides.gain_above) < std::abs(g_point - sides.gain_below);
      const int velocity = plant.StateIndex(signal_name::kVelocityMS);
      const double v_m_s = velocity >= 0 ? point.x[static_cast<std::size_t>(velocity)] : 0.0;
      lin.one_sided = fmt::format(
          "the operating point sits on a valve edge (spool at {:.4g} m), where the flow's slope "
          "changes: |G| at {:g} rad/s is {:.6g} m/V with the spool 1 % of its stroke above and "
          "{:.6g} m/V 1 % below ({:.1f} % apart); this model is the one {} it. {}",
          point.x[static_cast<std::size_t>(spool)], kProbeFrequencyRadS, sides.gain_above,
          sides.gain_below,
          100.0 * std::abs(sides.gain_above - sides.gain_below) /
              std::max(sides.gain_above, sides.gain_below),
          uses_above ? "above" : "below",
          v_m_s == 0.0 ? "Linearize at a velocity (--velocity-m-s, positive extends) to choose a "
                         "direction of motion."
                       : fmt::format("At {:g} m/s the spool that holds the motion is on the edge "
                                     "(a lap): a faster motion opens it past it.",
                                     v_m_s));
    } else if (!Near(g_point, sides.gain_above)) {
      // Exactly on an edge whose two sides agree (a symmetric critical centre at null): the
      // automatic derivative took the closed edge's zero slope, and the one-sided slopes, equal,
      // are the derivative.
      const Sides slopes = ProbeSpool(plant, point, position, spool, kSlopeProbeStrokeShare);
      lin.model.a = 0.5 * (slopes.above.a + slopes.below.a);
      lin.model.b = 0.5 * (slopes.above.b + slopes.below.b);
    }
  }
  lin.full = ToTransferFunctionScaled(StateScales(plant, lin.model.a.rows()), lin.model);
  CheckConversion(lin.model, lin.full);
  return lin;
}

std::span<const LinearOutput> LinearOutputs() {
  static constexpr LinearOutput kOutputs[] = {
      {"position", signal_name::kPositionM, "m", "position"},
      {"force", signal_name::kPistonForceN, "N", "piston force"},
      {"cap_pressure", signal_name::kCapPressurePa, "Pa", "cap-side pressure"},
      {"rod_pressure", signal_name::kRodPressurePa, "Pa", "rod-side pressure"},
      {"load_pressure", signal_name::kLoadPressurePa, "Pa", "load pressure"}};
  return kOutputs;
}

TransferFunction OutputTransfer(const Plant& plant, const PlantLinearization& lin,
                                std::string_view signal) {
  const int index = plant.SignalIndex(signal);
  if (index < 0)
    throw std::invalid_argument(fmt::format("the {} plant has no signal {}", plant.kind(), signal));
  const Eigen::Index n = lin.model.a.rows();
  const Eigen::VectorXd scales = StateScales(plant, n);
  StateSpace s = lin.model;
  s.c = Eigen::MatrixXd::Zero(1, n);
  if (index < n) {
    s.c(0, index) = 1.0;
  } else {
    // Steps of a thousand tolerances: far above the signal's rounding, and exact for a signal
    // linear in the states whatever their size.
    for (Eigen::Index i = 0; i < n; ++i) {
      const double h = 1e3 * scales(i);
      StateVector up = lin.point.x, down = lin.point.x;
      up[static_cast<std::size_t>(i)] += h;
      down[static_cast<std::size_t>(i)] -= h;
      s.c(0, i) = (plant.Signal(index, 0.0, up, 0) - plant.Signal(index, 0.0, down, 0)) / (2 * h);
    }
  }
  // The states kept: those the signal reads, or whose column of A, scaled, is more than rounding.
  const Eigen::MatrixXd scaled_a = scales.cwiseInverse().asDiagonal() * s.a * scales.asDiagonal();
  const double largest = scaled_a.cwiseAbs().maxCoeff();
  std::vector<Eigen::Index> kept;
  for (Eigen::Index i = 0; i < n; ++i)
    if (s.c(0, i) != 0.0 || scaled_a.col(i).cwiseAbs().maxCoeff() > kIntegratorShare * largest)
      kept.push_back(i);
  const auto count = static_cast<Eigen::Index>(kept.size());
  StateSpace reduced;
  reduced.a = Eigen::MatrixXd(count, count);
  reduced.b = Eigen::MatrixXd(count, 1);
  reduced.c = Eigen::MatrixXd(1, count);
  reduced.d = s.d;
  Eigen::VectorXd reduced_scales(count);
  for (Eigen::Index r = 0; r < count; ++r) {
    for (Eigen::Index c = 0; c < count; ++c) reduced.a(r, c) = s.a(kept[r], kept[c]);
    reduced.b(r, 0) = s.b(kept[r], 0);
    reduced.c(0, r) = s.c(0, kept[r]);
    reduced_scales(r) = scales(kept[r]);
  }
  const TransferFunction g = ToTransferFunctionScaled(reduced_scales, reduced);
  // Checked against the whole model: the dropped states must not have changed the response.
  CheckConversion(s, g);
  return g;
}

}  // namespace hydroservo
