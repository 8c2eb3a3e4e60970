#pragma once
// Jacobians of a scalar-templated right-hand side by forward-mode automatic differentiation
// (Eigen's AutoDiffScalar): exact to rounding, with no step size to choose.

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include "model/plant.h"
#include "model/plant_jacobian.h"

namespace hydroservo {

/// A scalar carrying its gradient with respect to N states and the command. Fixed-size, so that a
/// constant's gradient is a vector of zeros: a dynamic-size constant has an empty gradient, which
/// AutoDiffScalar's compound operators do not resize.
template <int N>
using AutoDiff = Eigen::AutoDiffScalar<Eigen::Matrix<double, N + 1, 1>>;

/// A and B of dx/dt = f(x, u) at (x, u) for the first N states; rhs(const AutoDiff<N>* x,
/// const AutoDiff<N>& u, AutoDiff<N>* dxdt) is the plant's right-hand side on N states.
template <int N, class Rhs>
PlantJacobian JacobianByAutoDiff(const StateVector& x, double command_v, Rhs rhs) {
  static_assert(N <= static_cast<int>(kMaxStates));
  std::array<AutoDiff<N>, N> xa, dx;
  for (int i = 0; i < N; ++i) xa[i] = AutoDiff<N>(x[i], N + 1, i);
  const AutoDiff<N> u(command_v, N + 1, N);
  rhs(xa.data(), u, dx.data());
  PlantJacobian j{Eigen::MatrixXd::Zero(N, N), Eigen::VectorXd::Zero(N)};
  for (int r = 0; r < N; ++r) {
    j.a.row(r) = dx[r].derivatives().template head<N>().transpose();
    j.b(r) = dx[r].derivatives()(N);
  }
  return j;
}

}  // namespace hydroservo
