#pragma once
// Jacobians of a scalar-templated right-hand side by forward-mode automatic differentiation
// (Eigen's AutoDiffScalar): exact to rounding, with no step size to choose.

#include <vector>

#include <unsupported/Eigen/AutoDiff>

#include "model/plant.h"

namespace hydroservo {

using AutoDiff = Eigen::AutoDiffScalar<Eigen::VectorXd>;

/// A and B of dx/dt = f(x, u) at (x, u) for the first n states; rhs(const AutoDiff* x,
/// const AutoDiff& u, AutoDiff* dxdt) is the plant's right-hand side on n states.
template <class Rhs>
PlantJacobian JacobianByAutoDiff(int n, const StateVector& x, double command_v, Rhs rhs) {
  std::vector<AutoDiff> xa(n), dx(n);
  for (int i = 0; i < n; ++i) xa[i] = AutoDiff(x[i], n + 1, i);
  const AutoDiff u(command_v, n + 1, n);
  rhs(xa.data(), u, dx.data());
  PlantJacobian j{Eigen::MatrixXd::Zero(n, n), Eigen::VectorXd::Zero(n)};
  for (int r = 0; r < n; ++r) {
    // A derivative that does not depend on any input has an empty gradient.
    if (dx[r].derivatives().size() == 0) continue;
    j.a.row(r) = dx[r].derivatives().head(n).transpose();
    j.b(r) = dx[r].derivatives()(n);
  }
  return j;
}

}  // namespace hydroservo
