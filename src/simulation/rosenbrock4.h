#pragma once
// Shampine's 4th-order Rosenbrock method: a one-step stiff solver.
//
// L. F. Shampine, "Implementation of Rosenbrock methods", ACM TOMS 8 (1982), in the Kaps-Rentrop
// form of Hairer & Wanner, Solving ODEs II, IV.7 (also Numerical Recipes' `stiff`). Each step
// solves four linear systems with one LU of (1 / (gamma h)) I - J and evaluates the right-hand
// side twice more; its embedded 3rd-order solution gives the error estimate. It is A-stable, its
// stability function tends to 1/3 at -infinity (not L-stable: the error control sees a stiff
// transient that a step does not damp).
//
// Written here rather than taken from Boost.Odeint's rosenbrock4 (an L-stable 6-stage method):
// that one is built on uBLAS, whose Boost 1.74 storage does not compile as C++20
// (std::allocator::construct is gone), and its controller takes one scalar tolerance where the
// states need one each.
//
// Why one step rather than CVODE's BDF: a held command that changes at a sample is a jump of the
// right-hand side, which a multistep method must restart behind at order 1 (the two stiff corners
// of bench/stiff_corners restarted at 279 samples a second), while a one-step method just starts
// the next step there with the step size it had. And BDF of order 3 to 5 is not A-stable: a
// lightly damped stiff mode (a light piston under a continuous PD) held it to tens of thousands
// of steps per simulated second.

#include <array>
#include <cstddef>

#include <Eigen/Core>
#include <Eigen/LU>

#include "model/plant.h"
#include "simulation/small_matrix.h"

namespace hydroservo {

namespace rosenbrock4 {
inline constexpr double kGamma = 0.5;
inline constexpr double kA21 = 2.0, kA31 = 48.0 / 25.0, kA32 = 6.0 / 25.0;
inline constexpr double kC21 = -8.0, kC31 = 372.0 / 25.0, kC32 = 12.0 / 5.0;
inline constexpr double kC41 = -112.0 / 125.0, kC42 = -54.0 / 125.0, kC43 = -2.0 / 5.0;
inline constexpr double kB1 = 19.0 / 9.0, kB2 = 1.0 / 2.0, kB3 = 25.0 / 108.0, kB4 = 125.0 / 108.0;
inline constexpr double kE1 = 17.0 / 54.0, kE2 = 7.0 / 36.0, kE3 = 0.0, kE4 = 125.0 / 108.0;
/// Time as one more state, t' = 1, with a zero Jacobian row: its stage increments over the step
/// (Numerical Recipes' c1x..c4x: 1/2, -3/2, 121/50, 29/250). Its stage values are the stage
/// times (t0 + h, t0 + 3h/5), and df/dt times them joins each stage's right-hand side.
inline constexpr double kT1 = kGamma;
inline constexpr double kT2 = kGamma * (1.0 + kC21 * kT1);
inline constexpr double kT3 = kGamma * (1.0 + kC31 * kT1 + kC32 * kT2);
inline constexpr double kT4 = kGamma * (1.0 + kC41 * kT1 + kC42 * kT2 + kC43 * kT3);
/// The error estimate's order + 1: the step-size exponent is 1 / kErrorOrder.
inline constexpr double kErrorOrder = 4.0;
}  // namespace rosenbrock4

/// The states a mode holds still (a spool on its stop): their derivative is 0 whatever the rest.
using HeldStates = std::array<bool, kMaxStates>;

/// One step of h_s from (t0_s, x0) of x' = f(t, x), given f0 = f(t0_s, x0), the Jacobian
/// J = df/dx there (n x n, n the integrated states) and df/dt there (0 for an autonomous system,
/// a held command): x1 and the error estimate x1 - x1_hat of the embedded 3rd-order solution.
/// `f(t_s, x, dxdt)` evaluates the right-hand side. Held states keep x0's value bit for bit (the
/// LU's row exchanges would blur their zero increments by an ulp) and have error 0; x1's entries
/// past n are x0's, the error's past n are not written. `Matrix` is SmallMatrix or, sized to the
/// run (n x n at compile time), a fixed-size Eigen matrix: its LU and solves are then unrolled,
/// where the dynamic ones' loops took 40 % of a 7-state run.
template <class Rhs, class Matrix>
void Rosenbrock4Step(const Rhs& f, std::size_t n, double t0_s, const StateVector& x0,
                     const StateVector& f0, const StateVector& dfdt, const Matrix& jacobian,
                     const HeldStates& held, double h_s, StateVector& x1, StateVector& error) {
  using namespace rosenbrock4;
  using Vector =
      Eigen::Matrix<double, Matrix::RowsAtCompileTime, 1, 0, Matrix::MaxRowsAtCompileTime, 1>;
  const auto m = static_cast<Eigen::Index>(n);
  const auto vec = [m](const StateVector& v) { return Eigen::Map<const Vector>(v.data(), m); };
  const Eigen::PartialPivLU<Matrix> lu(Matrix::Identity(m, m) * (1.0 / (kGamma * h_s)) - jacobian);
  const double gt1 = kT1 * h_s, gt2 = kT2 * h_s, gt3 = kT3 * h_s, gt4 = kT4 * h_s;
  const auto at = [&](const auto& dx) {
    StateVector y = x0;
    for (Eigen::Index i = 0; i < m; ++i)
      if (!held[static_cast<std::size_t>(i)]) y[static_cast<std::size_t>(i)] += dx[i];
    return y;
  };
  StateVector fs;
  const Vector g1 = lu.solve(vec(f0) + gt1 * vec(dfdt));
  f(t0_s + kA21 * gt1, at(kA21 * g1), fs);
  const Vector g2 = lu.solve(vec(fs) + gt2 * vec(dfdt) + (kC21 / h_s) * g1);
  f(t0_s + kA31 * gt1 + kA32 * gt2, at(kA31 * g1 + kA32 * g2), fs);
  const Vector f3 = vec(fs);
  const Vector g3 = lu.solve(f3 + gt3 * vec(dfdt) + (1.0 / h_s) * (kC31 * g1 + kC32 * g2));
  const Vector g4 =
      lu.solve(f3 + gt4 * vec(dfdt) + (1.0 / h_s) * (kC41 * g1 + kC42 * g2 + kC43 * g3));
  x1 = at(kB1 * g1 + kB2 * g2 + kB3 * g3 + kB4 * g4);
  const Vector e = kE1 * g1 + kE2 * g2 + kE3 * g3 + kE4 * g4;
  for (Eigen::Index i = 0; i < m; ++i)
    error[static_cast<std::size_t>(i)] = held[static_cast<std::size_t>(i)] ? 0.0 : e[i];
}

}  // namespace hydroservo
