#pragma once
// Shampine's 4th-order Rosenbrock method: a one-step stiff solver for the sampled loop.
//
// L. F. Shampine, "Implementation of Rosenbrock methods", ACM TOMS 8 (1982), in the Kaps-Rentrop
// form of Hairer & Wanner, Solving ODEs II, IV.7 (also Numerical Recipes' `stiff`). Each step
// solves four linear systems with one LU of (1 / (gamma h)) I - J and evaluates the right-hand
// side twice more; its embedded 3rd-order solution gives the error estimate. It is A-stable, its
// stability function tends to 1/3 at -infinity (not L-stable: the error control sees a stiff
// transient that a step does not damp).
//
// Why one step rather than CVODE's BDF: a held command that changes at a sample is a jump of the
// right-hand side, which a multistep method must restart behind at order 1 (the two stiff corners
// of bench/stiff_corners restarted at 279 samples a second), while a one-step method just starts
// the next step there with the step size it had.

#include <array>
#include <cstddef>

#include <Eigen/Core>
#include <Eigen/LU>

#include "model/plant.h"

namespace hydroservo {

namespace rosenbrock4 {
inline constexpr double kGamma = 0.5;
inline constexpr double kA21 = 2.0, kA31 = 48.0 / 25.0, kA32 = 6.0 / 25.0;
inline constexpr double kC21 = -8.0, kC31 = 372.0 / 25.0, kC32 = 12.0 / 5.0;
inline constexpr double kC41 = -112.0 / 125.0, kC42 = -54.0 / 125.0, kC43 = -2.0 / 5.0;
inline constexpr double kB1 = 19.0 / 9.0, kB2 = 1.0 / 2.0, kB3 = 25.0 / 108.0, kB4 = 125.0 / 108.0;
inline constexpr double kE1 = 17.0 / 54.0, kE2 = 7.0 / 36.0, kE3 = 0.0, kE4 = 125.0 / 108.0;
/// The 2nd and 3rd stages' times as fractions of the step. The right-hand side is autonomous under
/// a held command, so they only date its evaluations.
inline constexpr double kC2 = 1.0, kC3 = 3.0 / 5.0;
/// The error estimate's order + 1: the step-size exponent is 1 / kErrorOrder.
inline constexpr double kErrorOrder = 4.0;
}  // namespace rosenbrock4

/// Up to kMaxStates entries, on the stack.
inline constexpr int kMaxStatesInt = static_cast<int>(kMaxStates);
using SmallMatrix =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxStatesInt, kMaxStatesInt>;
using SmallVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxStatesInt, 1>;

/// One step of h from (t0_s, x0) of the autonomous system x' = f(x), given f0 = f(x0) and the
/// Jacobian J = df/dx there (n x n, n the integrated states): x1 and the error estimate x1 - x1_hat
/// of the embedded 3rd-order solution. `f(t_s, x, dxdt)` evaluates the right-hand side; entries of
/// x1 and error past n are x0's and 0.
template <class Rhs>
void Rosenbrock4Step(const Rhs& f, std::size_t n, double t0_s, const StateVector& x0,
                     const StateVector& f0, const SmallMatrix& jacobian, double h, StateVector& x1,
                     StateVector& error) {
  using namespace rosenbrock4;
  const auto m = static_cast<Eigen::Index>(n);
  const auto vec = [m](const StateVector& v) {
    return Eigen::Map<const Eigen::VectorXd>(v.data(), m);
  };
  const Eigen::PartialPivLU<SmallMatrix> lu(SmallMatrix::Identity(m, m) * (1.0 / (kGamma * h)) -
                                            jacobian);
  // A state a mode holds (the spool on its stop) has a zero derivative and a zero Jacobian row:
  // it stays bit for bit, where the LU's row exchanges would blur its increments by an ulp.
  std::array<bool, kMaxStates> held{};
  for (Eigen::Index i = 0; i < m; ++i)
    held[static_cast<std::size_t>(i)] =
        f0[static_cast<std::size_t>(i)] == 0.0 && jacobian.row(i).isZero(0.0);
  const auto at = [&](const auto& dx) {
    StateVector y = x0;
    for (Eigen::Index i = 0; i < m; ++i)
      if (!held[static_cast<std::size_t>(i)]) y[static_cast<std::size_t>(i)] += dx[i];
    return y;
  };
  StateVector fs;
  const SmallVector g1 = lu.solve(vec(f0));
  f(t0_s + kC2 * h, at(kA21 * g1), fs);
  const SmallVector g2 = lu.solve(vec(fs) + (kC21 / h) * g1);
  f(t0_s + kC3 * h, at(kA31 * g1 + kA32 * g2), fs);
  const SmallVector f3 = vec(fs);
  const SmallVector g3 = lu.solve(f3 + (1.0 / h) * (kC31 * g1 + kC32 * g2));
  const SmallVector g4 = lu.solve(f3 + (1.0 / h) * (kC41 * g1 + kC42 * g2 + kC43 * g3));
  x1 = at(kB1 * g1 + kB2 * g2 + kB3 * g3 + kB4 * g4);
  const SmallVector e = kE1 * g1 + kE2 * g2 + kE3 * g3 + kE4 * g4;
  error.fill(0.0);
  for (Eigen::Index i = 0; i < m; ++i)
    if (!held[static_cast<std::size_t>(i)]) error[static_cast<std::size_t>(i)] = e[i];
}

}  // namespace hydroservo
