#include "model/steady_motion.h"

#include <array>
#include <cmath>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>

#include <Eigen/QR>

#include "model/plant_jacobian.h"
#include "model/signal_names.h"

namespace hydroservo {
namespace {

constexpr int kMaxIterations = 60;
// Converged once the last step moved every unknown by less than this share of its absolute
// tolerance: far below what the solver resolves.
constexpr double kStepShareOfTolerance = 1e-3;
// The spool's starts, as shares of its stroke: moving, about what a slow motion needs, and then
// wider ones past an overlapped valve's closed band (where every edge is shut, the flows have no
// slope and Newton no direction); at rest, a crack that passes no more than a seal's leakage, so
// that the first step does not drain a chamber to the tank (a steady state too, with every
// pressure at the tank's).
constexpr std::array<double, 3> kStartOpeningsMoving{0.01, 0.1, 0.4};
constexpr std::array<double, 1> kStartOpeningAtRest{1e-6};
// A pressure within this share of the supply of 0 or P_s is at a rail.
constexpr double kInteriorShare = 0.01;

struct Layout {
  int n = 0;
  int position = -1;
  std::vector<int> free;  ///< the states solved for; the command is the last unknown
  std::vector<int> rows;  ///< the derivatives set to zero: all but the position's
  Eigen::VectorXd scale;  ///< of each unknown: its state's default tolerance, or the command's
};

Layout MakeLayout(const Plant& plant) {
  Layout l;
  l.n = static_cast<int>(plant.states().size());
  l.position = plant.StateIndex(signal_name::kPositionM);
  const int velocity = plant.StateIndex(signal_name::kVelocityMS);
  if (l.position < 0 || velocity < 0)
    throw std::invalid_argument(fmt::format(
        "the {} plant has no position_m and velocity_m_s states to hold", plant.kind()));
  for (int i = 0; i < l.n; ++i) {
    if (i != l.position && i != velocity) l.free.push_back(i);
    if (i != l.position) l.rows.push_back(i);
  }
  l.scale.resize(static_cast<Eigen::Index>(l.free.size()) + 1);
  for (std::size_t c = 0; c < l.free.size(); ++c)
    l.scale(static_cast<Eigen::Index>(c)) =
        plant.states()[static_cast<std::size_t>(l.free[c])].default_absolute_tolerance;
  l.scale(l.scale.size() - 1) = 1e-7 * plant.ranges().max_command_v;
  return l;
}

Eigen::VectorXd Residual(const Plant& plant, const Layout& l, const StateVector& x, double u) {
  StateVector dxdt{};
  plant.Derivatives(0.0, x, u, 0, dxdt);
  Eigen::VectorXd r(static_cast<Eigen::Index>(l.rows.size()));
  for (std::size_t i = 0; i < l.rows.size(); ++i)
    r(static_cast<Eigen::Index>(i)) = dxdt[static_cast<std::size_t>(l.rows[i])];
  return r;
}

// The Jacobian of the residual in the scaled unknowns z_c / scale_c.
Eigen::MatrixXd ScaledJacobian(const Plant& plant, const Layout& l, const StateVector& x,
                               double u) {
  const PlantJacobian j = plant.Linearize(0.0, x, u);
  const auto rows = static_cast<Eigen::Index>(l.rows.size());
  Eigen::MatrixXd m(rows, rows);
  for (Eigen::Index r = 0; r < rows; ++r) {
    const int row = l.rows[static_cast<std::size_t>(r)];
    for (std::size_t c = 0; c < l.free.size(); ++c)
      m(r, static_cast<Eigen::Index>(c)) =
          j.a(row, l.free[c]) * l.scale(static_cast<Eigen::Index>(c));
    m(r, rows - 1) = j.b(row) * l.scale(rows - 1);
  }
  return m;
}

void Apply(const Layout& l, const Eigen::VectorXd& z, StateVector& x, double& u) {
  for (std::size_t c = 0; c < l.free.size(); ++c)
    x[static_cast<std::size_t>(l.free[c])] = z(static_cast<Eigen::Index>(c));
  u = z(z.size() - 1);
}

// A motion faster than the valve's full opening drives the iteration past the command's range (or
// into a chamber's cavitation floor, where the Jacobian loses rank): said as such.
void RequireWithinValve(const Plant& plant, const SteadyMotion& s, double velocity_m_s) {
  const double max_v = plant.ranges().max_command_v;
  if (!(std::abs(s.command_v) <= max_v))
    throw std::invalid_argument(fmt::format(
        "the steady motion at velocity {:g} m/s needs a command of {:g} V, beyond the valve's "
        "{:g} V: it is faster than the valve opens",
        velocity_m_s, s.command_v, max_v));
}

// Damped Newton from `start` (its position and velocity already set).
SteadyMotion Newton(const Plant& plant, const Layout& l, SteadyMotion s, double position_m,
                    double velocity_m_s) {
  const auto unknowns = static_cast<Eigen::Index>(l.rows.size());
  Eigen::VectorXd z(unknowns);
  for (std::size_t c = 0; c < l.free.size(); ++c)
    z(static_cast<Eigen::Index>(c)) = s.x[static_cast<std::size_t>(l.free[c])];
  z(unknowns - 1) = s.command_v;

  // Each derivative weighed by its size at the start, so that the line search compares rates in
  // Pa/s and m/s^2 on one footing; the rows are equilibrated again for the rank test.
  Eigen::VectorXd row_weight =
      ScaledJacobian(plant, l, s.x, s.command_v).rowwise().lpNorm<Eigen::Infinity>();
  for (Eigen::Index r = 0; r < unknowns; ++r)
    row_weight(r) = row_weight(r) > 0.0 ? 1.0 / row_weight(r) : 1.0;
  auto merit = [&](const StateVector& x, double u) {
    return (row_weight.asDiagonal() * Residual(plant, l, x, u)).norm();
  };
  double merit_now = merit(s.x, s.command_v);
  const auto decompose = [&](const StateVector& x, double u) {
    Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(row_weight.asDiagonal() *
                                                   ScaledJacobian(plant, l, x, u));
    qr.setThreshold(1e-12);
    return qr;
  };
  for (int it = 1; it <= kMaxIterations; ++it) {
    const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr = decompose(s.x, s.command_v);
    if (qr.rank() < unknowns) {
      RequireWithinValve(plant, s, velocity_m_s);
      // On the two-chamber plant an internal leakage only moves oil between the chambers, so
      // their common pressure stays free: only an external one fixes it.
      const bool chambers = plant.kind() == "two_chamber";
      throw std::invalid_argument(fmt::format(
          "no unique steady state of the {} plant at position {:g} m, velocity {:g} m/s: the "
          "Jacobian has rank {} of {} (a closed valve holds the chambers at any pressure unless "
          "oil can leave them; give {} or a velocity)",
          plant.kind(), position_m, velocity_m_s, qr.rank(), unknowns,
          chambers ? "external_leakage_m3_per_s_pa (internal leakage only moves oil between the "
                     "chambers)"
                   : "leakage_m3_per_s_pa"));
    }
    const Eigen::VectorXd step_scaled =
        qr.solve(-(row_weight.asDiagonal() * Residual(plant, l, s.x, s.command_v)));
    const Eigen::VectorXd step = step_scaled.cwiseProduct(l.scale);
    double accepted_lambda = 0.0;
    for (double lambda = 1.0; lambda > 0x1p-40 && accepted_lambda == 0.0; lambda *= 0.5) {
      StateVector x_try = s.x;
      double u_try = 0.0;
      Apply(l, z + lambda * step, x_try, u_try);
      if (plant.CheckState(x_try)) continue;
      const double m = merit(x_try, u_try);
      const bool negligible =
          lambda * step_scaled.lpNorm<Eigen::Infinity>() < kStepShareOfTolerance;
      if (!(m < merit_now) && !negligible) continue;
      // A motion needs an open valve: a step into an overlapped valve's closed band, where no
      // direction is left, is shortened. (At rest a closed valve is the answer, and its lost
      // rank is reported.)
      if (velocity_m_s != 0.0 && !negligible && decompose(x_try, u_try).rank() < unknowns) continue;
      z += lambda * step;
      s.x = x_try;
      s.command_v = u_try;
      merit_now = m;
      accepted_lambda = lambda;
    }
    s.newton_iterations = it;
    if (accepted_lambda == 0.0)
      throw std::invalid_argument(fmt::format(
          "no steady state of the {} plant found at position {:g} m, velocity {:g} m/s: the "
          "Newton iteration stalled after {} steps (the motion may not exist at this operating "
          "point)",
          plant.kind(), position_m, velocity_m_s, it));
    if (step_scaled.lpNorm<Eigen::Infinity>() < kStepShareOfTolerance) break;
    if (it == kMaxIterations)
      throw std::invalid_argument(fmt::format(
          "no steady state of the {} plant found at position {:g} m, velocity {:g} m/s within {} "
          "Newton steps",
          plant.kind(), position_m, velocity_m_s, kMaxIterations));
  }
  RequireWithinValve(plant, s, velocity_m_s);
  plant.ValidateInitialState(s.x);
  return s;
}

// Every pressure state well inside [0, P_s]: the steady motion a user means, rather than one
// with a chamber drained to the tank or filled to the supply (steady states too, where an edge
// has no drop and passes nothing).
bool Interior(const Plant& plant, const SteadyMotion& s) {
  const double ps = plant.ranges().supply_pressure_pa;
  for (std::size_t i = 0; i < plant.states().size(); ++i)
    if (plant.states()[i].unit == "Pa" &&
        !(s.x[i] > kInteriorShare * ps && s.x[i] < (1.0 - kInteriorShare) * ps))
      return false;
  return true;
}

}  // namespace

SteadyMotion FindSteadyMotion(const Plant& plant, const StateVector& guess, double position_m,
                              double velocity_m_s) {
  const double half_m = plant.ranges().half_stroke_m;
  if (!(std::abs(position_m) < half_m))
    throw std::invalid_argument(fmt::format(
        "position {:g} m lies outside the stroke (-{:g}, {:g}) m (plant half_stroke_m = {:g}): "
        "the piston rests on its end stop there, in no steady motion",
        position_m, half_m, half_m, half_m));
  const Layout l = MakeLayout(plant);
  const double ps = plant.ranges().supply_pressure_pa;
  const int spool = plant.StateIndex(signal_name::kSpoolPositionM);
  // Starts: the guess, then the pressures at half the supply; each with the spool cracked open
  // (a spool at exactly the null of a critical centre closes every edge, where the flows' slope
  // is zero and Newton has no direction) toward the motion, then away from it. A steady state
  // can sit on either side of an edge, and Newton's linear model of one side does not see the
  // other.
  std::vector<SteadyMotion> starts;
  // A guess with its spool off centre starts there, once per side and supply.
  const bool spool_guessed = spool < 0 || guess[static_cast<std::size_t>(spool)] != 0.0;
  const std::span<const double> openings = velocity_m_s == 0.0 || spool_guessed
                                               ? std::span<const double>(kStartOpeningAtRest)
                                               : kStartOpeningsMoving;
  for (bool half_supply : {false, true})
    for (double opening : openings)
      for (double side : {1.0, -1.0}) {
        SteadyMotion start;
        start.x = guess;
        start.x[static_cast<std::size_t>(l.position)] = position_m;
        start.x[static_cast<std::size_t>(plant.StateIndex(signal_name::kVelocityMS))] =
            velocity_m_s;
        for (int i : l.free) {
          double& xi = start.x[static_cast<std::size_t>(i)];
          if (plant.states()[static_cast<std::size_t>(i)].unit == "Pa" &&
              (half_supply || xi == 0.0))
            xi = 0.5 * ps;
        }
        if (!spool_guessed)
          start.x[static_cast<std::size_t>(spool)] = side * (velocity_m_s < 0.0 ? -1.0 : 1.0) *
                                                     opening * plant.ranges().max_spool_position_m;
        starts.push_back(start);
      }
  std::optional<SteadyMotion> found;
  std::string first_error;
  for (const SteadyMotion& start : starts) {
    try {
      const SteadyMotion s = Newton(plant, l, start, position_m, velocity_m_s);
      if (Interior(plant, s)) return s;
      if (!found) found = s;
    } catch (const std::invalid_argument& e) {
      if (first_error.empty()) first_error = e.what();
    }
  }
  if (found) return *found;
  throw std::invalid_argument(first_error);
}

}  // namespace hydroservo
