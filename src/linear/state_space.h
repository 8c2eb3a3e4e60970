#pragma once
// SISO state space x' = A x + B u, y = C x + D u (or x[k+1] = A x[k] + B u[k] with a sample time).

#include <Eigen/Dense>

#include "linear/transfer_function.h"

namespace hydroservo {

struct StateSpace {
  Eigen::MatrixXd a, b, c, d;
  double sample_time_s = 0.0;

  int order() const { return static_cast<int>(a.rows()); }
  /// @throws std::invalid_argument when the shapes do not fit a single-input single-output system.
  void Validate() const;
};

/// Controllable canonical form of a proper transfer function.
StateSpace ToStateSpace(const TransferFunction& g);
/// C (sI - A)^-1 B + D from the characteristic polynomials of A and A - B C (SISO identity
/// det(sI - A + B C) = det(sI - A) (1 + C (sI - A)^-1 B)).
TransferFunction ToTransferFunction(const StateSpace& s);
/// det(sI - M) from the eigenvalues of M.
Polynomial CharacteristicPolynomial(const Eigen::MatrixXd& m);

}  // namespace hydroservo
