#include "simulation/solver_choice.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <Eigen/Eigenvalues>

namespace hydroservo {
namespace {

double SpectralRadius(const Eigen::MatrixXd& a) {
  if (a.size() == 0 || !a.allFinite()) return 0.0;
  const Eigen::VectorXcd lambda = Eigen::EigenSolver<Eigen::MatrixXd>(a, false).eigenvalues();
  return lambda.cwiseAbs().maxCoeff();
}

}  // namespace

SolverChoice ChooseSolver(SolverMethod requested, const Plant& plant, const StateVector& x0,
                          double step_scale_s) {
  SolverChoice c;
  c.requested = requested;
  c.step_scale_s = step_scale_s;
  std::vector<StateVector> probes{x0};
  const int spool = plant.StateIndex("spool_position_m");
  if (spool >= 0)
    for (double side : {1.0, -1.0}) {
      StateVector x = x0;
      x[static_cast<std::size_t>(spool)] = side * plant.ranges().max_spool_position_m;
      probes.push_back(x);
    }
  for (const StateVector& x : probes)
    c.spectral_radius_per_s =
        std::max(c.spectral_radius_per_s, SpectralRadius(plant.Linearize(0.0, x, 0.0).a));
  c.stiffness_index = c.spectral_radius_per_s * step_scale_s;
  c.method = requested;
  if (requested == SolverMethod::kAuto)
    c.method = c.stiffness_index > kStiffnessLimit ? SolverMethod::kBdf : SolverMethod::kDopri5;
  return c;
}

std::string Explain(const SolverChoice& c) {
  const std::string index =
      fmt::format("stiffness index {:.3g} = spectral radius {:.3g} 1/s x {:.3g} s",
                  c.stiffness_index, c.spectral_radius_per_s, c.step_scale_s);
  if (c.requested == SolverMethod::kAuto)
    return fmt::format("auto chose {}: {} {} {:g}", ToString(c.method), index,
                       c.method == SolverMethod::kBdf ? ">" : "<=", kStiffnessLimit);
  return fmt::format("{} as requested ({}; auto would choose {})", ToString(c.method), index,
                     c.stiffness_index > kStiffnessLimit ? "bdf" : "dopri5");
}

}  // namespace hydroservo
