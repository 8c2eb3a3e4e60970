#include "simulation/solver_choice.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <vector>

#include <fmt/format.h>
#include <Eigen/Eigenvalues>

#include "model/plant_jacobian.h"
#include "model/signal_names.h"
#include "model/spool_valve.h"
#include "model/supply_unit.h"

namespace hydroservo {
namespace {

Eigen::VectorXcd Eigenvalues(const Eigen::MatrixXd& a) {
  if (a.size() == 0 || !a.allFinite()) return {};
  return Eigen::EigenSolver<Eigen::MatrixXd>(a, false).eigenvalues();
}

double SpectralRadius(const Eigen::MatrixXd& a) {
  const Eigen::VectorXcd lambda = Eigenvalues(a);
  return lambda.size() == 0 ? 0.0 : lambda.cwiseAbs().maxCoeff();
}

// Keeps in c the fastest mode of `lambda` outside BDF5's stability sector.
void NoteLightlyDampedMode(const Eigen::VectorXcd& lambda, SolverChoice& c) {
  for (const std::complex<double>& l : lambda) {
    const double radius_per_s = std::abs(l);
    // CVODE's steps are its own, whatever the sample period or output step: any ringing mode.
    if (!(radius_per_s > 0.0)) continue;
    const double damping = -l.real() / radius_per_s;
    if (damping >= kBdf5SectorDamping || radius_per_s <= c.lightly_damped_mode_rad_s) continue;
    c.lightly_damped_mode_rad_s = radius_per_s;
    c.lightly_damped_mode_damping = damping;
  }
}

// The Jacobian without the spool's two states (index `spool` and the next): with the spool in
// closed form its position is an input of the rest, not a state.
Eigen::MatrixXd WithoutSpool(const Eigen::MatrixXd& a, Eigen::Index spool) {
  const Eigen::Index n = a.rows();
  std::vector<Eigen::Index> keep;
  for (Eigen::Index i = 0; i < n; ++i)
    if (i != spool && i != spool + 1) keep.push_back(i);
  return a(keep, keep);
}

// What auto runs for the indices in c.
void DecideAuto(SolverChoice& c, const Plant& plant, bool command_held) {
  c.auto_method = SolverMethod::kDopri5;
  c.auto_spool_in_closed_form = false;
  if (c.stiffness_index <= kStiffnessLimit) return;
  // rosenbrock, not CVODE's BDF: under a sampled controller BDF restarts behind every command
  // change, under a continuous one its orders 3-5 are not A-stable and a light piston's lightly
  // damped mode held it to 58,000 steps per simulated second (mass 1e-3 kg, 330 times the
  // default; rosenbrock 506 steps, 2.7 times).
  c.auto_method = SolverMethod::kRosenbrock;
  // Under a held command, a stiff spool (its own index, the step over its response time, past the
  // limit) in closed form leaves dopri5 the hydraulics, where rosenbrock, whose stability
  // function is 1/3 at infinity, is held to the spool's transient at every command change (151
  // times the default). A slow spool stays stepped under rosenbrock, whatever else is stiff (the
  // closed form would leave dopri5 that stiffness: mass 0.00919 kg cost 19 times the default so,
  // 5 under rosenbrock). In an experiment, bdf with the spool in closed form (no restart at a new
  // command, the order capped at 2 for the light-mass corner) took 18 % fewer steps but was
  // 5e-7 m off rk4 on both corners, where plain bdf is 5e-8 m off.
  const SpoolValve* spool = plant.spool();
  if (command_held && spool && c.step_scale_s / spool->response_time_s() > kStiffnessLimit &&
      c.stiffness_index_without_spool <= kClosedFormSpoolStiffnessLimit) {
    c.auto_method = SolverMethod::kDopri5;
    c.auto_spool_in_closed_form = true;
  }
}

}  // namespace

SolverChoice ChooseSolver(SolverMethod requested, const Plant& plant, const StateVector& x0,
                          double step_scale_s, bool command_held) {
  SolverChoice c;
  c.requested = requested;
  c.step_scale_s = step_scale_s;
  const SpoolValve* spool = plant.spool();
  std::vector<StateVector> probes{x0};
  if (spool)
    for (double side : {1.0, -1.0}) {
      StateVector x = x0;
      x[static_cast<std::size_t>(spool->position_index())] =
          side * plant.ranges().max_spool_position_m;
      probes.push_back(x);
    }
  // A relief valve shut at the start may open later (a dwell against the running pump), and open
  // it is the supply node's stiffest state: probed half open, in the override's middle.
  if (const SupplyUnit* supply = plant.supply()) {
    const PumpSupplyParameters& p = supply->parameters();
    StateVector x = x0;
    for (const char* name : {signal_name::kSupplyPressurePa, signal_name::kReliefControlPressurePa})
      if (const int i = plant.StateIndex(name); i >= 0)
        x[static_cast<std::size_t>(i)] = p.relief_cracking_pressure_pa + 0.5 * p.relief_override_pa;
    probes.push_back(x);
  }
  double radius_without_spool_per_s = 0.0;
  for (const StateVector& x : probes) {
    const Eigen::MatrixXd a = plant.Linearize(0.0, x, 0.0).a;
    const Eigen::VectorXcd lambda = Eigenvalues(a);
    if (lambda.size() > 0)
      c.spectral_radius_per_s = std::max(c.spectral_radius_per_s, lambda.cwiseAbs().maxCoeff());
    if (requested == SolverMethod::kBdf) NoteLightlyDampedMode(lambda, c);
    if (spool)
      radius_without_spool_per_s = std::max(
          radius_without_spool_per_s, SpectralRadius(WithoutSpool(a, spool->position_index())));
  }
  // At rest, friction's steep slope at v = 0 damps the hydraulic mode; in motion it may ring.
  // One more probe, for the BDF note alone (auto's indices stay the rest probes'): the piston
  // crossing half its stroke in a second.
  if (const int velocity = plant.StateIndex(signal_name::kVelocityMS);
      requested == SolverMethod::kBdf && velocity >= 0) {
    const double probe_speed_m_s = plant.ranges().half_stroke_m / 1.0;
    StateVector moving = x0;
    moving[static_cast<std::size_t>(velocity)] = probe_speed_m_s;
    NoteLightlyDampedMode(Eigenvalues(plant.Linearize(0.0, moving, 0.0).a), c);
  }
  c.stiffness_index = c.spectral_radius_per_s * step_scale_s;
  c.stiffness_index_without_spool = radius_without_spool_per_s * step_scale_s;
  DecideAuto(c, plant, command_held);
  c.method = requested;
  if (requested == SolverMethod::kAuto) {
    c.method = c.auto_method;
    c.spool_in_closed_form = c.auto_spool_in_closed_form;
  }
  return c;
}

std::string Explain(const SolverChoice& c) {
  const std::string index =
      fmt::format("stiffness index {:.3g} = spectral radius {:.3g} 1/s x {:.3g} s",
                  c.stiffness_index, c.spectral_radius_per_s, c.step_scale_s);
  const auto name = [](SolverMethod m, bool closed) {
    return ToString(m) + (closed ? " with the spool in closed form" : "");
  };
  if (c.requested == SolverMethod::kAuto && c.spool_in_closed_form)
    return fmt::format("auto chose {}: {} > {:g}, {:.3g} without the spool", name(c.method, true),
                       index, kStiffnessLimit, c.stiffness_index_without_spool);
  if (c.requested == SolverMethod::kAuto)
    return fmt::format("auto chose {}: {} {} {:g}", ToString(c.method), index,
                       c.method == SolverMethod::kDopri5 ? "<=" : ">", kStiffnessLimit);
  std::string line = fmt::format("{} as requested ({}; auto would choose {})",
                                 name(c.method, c.spool_in_closed_form), index,
                                 name(c.auto_method, c.auto_spool_in_closed_form));
  if (c.method == SolverMethod::kBdf && c.lightly_damped_mode_rad_s > 0.0) {
    int lowest_order = 5;
    while (lowest_order > 3 && c.lightly_damped_mode_damping < kBdfSectorDamping[lowest_order - 4])
      --lowest_order;
    line += fmt::format(
        "; a mode at {:.3g} rad/s with damping ratio {:.2g} lies outside the stability sector of "
        "{}, where its errors can pass the tolerance many times over (rosenbrock is A-stable; "
        "README, Solvers)",
        c.lightly_damped_mode_rad_s, c.lightly_damped_mode_damping,
        lowest_order == 5 ? std::string("BDF5")
                          : fmt::format("BDF's orders {} to 5", lowest_order));
  }
  return line;
}

}  // namespace hydroservo
