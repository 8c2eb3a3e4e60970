// The Rosenbrock stepper against exact solutions: its stability function against exp(z) (order
// 4 at z -> 0, 1/3 at z -> -infinity: A-stable, not L-stable), its global error on a nonlinear
// problem falling as h^4, and its error estimate as h^4 (the embedded solution is of order 3).
// A wrong coefficient in rosenbrock4.h breaks at least one of the orders.

#include "simulation/rosenbrock4.h"

#include <cmath>

#include <gtest/gtest.h>

namespace hydroservo {
namespace {

const StateVector kAutonomous{};  // df/dt = 0
const HeldStates kNoneHeld{};

// One step of x' = z x (h = 1): the stability function R(z).
double StabilityFunction(double z) {
  const auto f = [z](double, const StateVector& x, StateVector& d) {
    d.fill(0.0);
    d[0] = z * x[0];
  };
  StateVector x0{}, f0{}, x1{}, error{};
  x0[0] = 1.0;
  f(0.0, x0, f0);
  SmallMatrix jacobian(1, 1);
  jacobian(0, 0) = z;
  Rosenbrock4Step(f, 1, 0.0, x0, f0, kAutonomous, jacobian, kNoneHeld, 1.0, x1, error);
  return x1[0];
}

TEST(Rosenbrock4, StabilityFunctionIsExpToFourthOrder) {
  // R(z) - exp(z) = C z^5 + O(z^6): halving z divides the gap by 32.
  const double gap1 = StabilityFunction(-0.02) - std::exp(-0.02);
  const double gap2 = StabilityFunction(-0.01) - std::exp(-0.01);
  EXPECT_NEAR(gap1 / gap2, 32.0, 1.0);
  EXPECT_LT(std::abs(gap1), 1e-9);
}

TEST(Rosenbrock4, DampsAStiffModeByAThirdPerStep) {
  EXPECT_NEAR(StabilityFunction(-1e12), 1.0 / 3.0, 1e-9);
  for (double z : {-1.0, -10.0, -1e3, -1e6}) EXPECT_LT(std::abs(StabilityFunction(z)), 1.0) << z;
}

// x' = x^2 from x(0) = 0.5: x(t) = 1 / (2 - t), so x(1) = 1. Returns the error at t = 1 after
// `steps` equal steps, and the first step's error estimate.
struct Errors {
  double global, first_estimate;
};
Errors SquareLaw(int steps) {
  const auto f = [](double, const StateVector& x, StateVector& d) {
    d.fill(0.0);
    d[0] = x[0] * x[0];
  };
  const double h = 1.0 / steps;
  StateVector x{}, fx{}, x1{}, error{};
  x[0] = 0.5;
  double first_estimate = 0.0;
  for (int k = 0; k < steps; ++k) {
    f(k * h, x, fx);
    SmallMatrix jacobian(1, 1);
    jacobian(0, 0) = 2.0 * x[0];
    Rosenbrock4Step(f, 1, k * h, x, fx, kAutonomous, jacobian, kNoneHeld, h, x1, error);
    if (k == 0) first_estimate = std::abs(error[0]);
    x = x1;
  }
  return {std::abs(x[0] - 1.0), first_estimate};
}

TEST(Rosenbrock4, GlobalErrorFallsAsTheFourthPowerOfTheStep) {
  const Errors coarse = SquareLaw(20), fine = SquareLaw(40);
  EXPECT_NEAR(std::log2(coarse.global / fine.global), 4.0, 0.25);
  EXPECT_LT(fine.global, 1e-6);
}

// x' = -50 (x - sin t) + cos t from x(0) = 0: x(t) = sin t, stiff (lambda = -50) and driven by
// time, which the step takes through df/dt. Returns the error at t = 1 after `steps` steps.
double DrivenError(int steps) {
  const auto f = [](double t, const StateVector& x, StateVector& d) {
    d.fill(0.0);
    d[0] = -50.0 * (x[0] - std::sin(t)) + std::cos(t);
  };
  const double h = 1.0 / steps;
  StateVector x{}, fx{}, dfdt{}, x1{}, error{};
  SmallMatrix jacobian(1, 1);
  jacobian(0, 0) = -50.0;
  for (int k = 0; k < steps; ++k) {
    const double t = k * h;
    f(t, x, fx);
    dfdt[0] = 50.0 * std::cos(t) - std::sin(t);
    Rosenbrock4Step(f, 1, t, x, fx, dfdt, jacobian, kNoneHeld, h, x1, error);
    x = x1;
  }
  return std::abs(x[0] - std::sin(1.0));
}

TEST(Rosenbrock4, TakesTimeDependenceToFourthOrder) {
  // Without df/dt, or with its stage coefficients wrong, the order falls to 1 or 2.
  // h lambda = 0.06 and 0.03: past the stiff range, where the order shows.
  EXPECT_NEAR(std::log2(DrivenError(800) / DrivenError(1600)), 4.0, 0.3);
  EXPECT_LT(DrivenError(1600), 1e-10);
}

TEST(Rosenbrock4, ErrorEstimateFallsAsTheFourthPowerOfTheStep) {
  const Errors coarse = SquareLaw(20), fine = SquareLaw(40);
  EXPECT_NEAR(std::log2(coarse.first_estimate / fine.first_estimate), 4.0, 0.3);
}

TEST(Rosenbrock4, KeepsAHeldStateBitForBit) {
  // x0' = 0 (held), x1' = -1e6 (x1 - x0): a stiff row coupled to the held state, whose large
  // Jacobian entry in the held state's column makes the LU exchange rows.
  const auto f = [](double, const StateVector& x, StateVector& d) {
    d.fill(0.0);
    d[1] = -1e6 * (x[1] - x[0]);
  };
  StateVector x0{}, f0{}, x1{}, error{};
  x0 = {2.38e-4, 1e-4};
  f(0.0, x0, f0);
  SmallMatrix jacobian = SmallMatrix::Zero(2, 2);
  jacobian(1, 0) = 1e6;
  jacobian(1, 1) = -1e6;
  HeldStates held{};
  held[0] = true;
  Rosenbrock4Step(f, 2, 0.0, x0, f0, kAutonomous, jacobian, held, 1e-3, x1, error);
  EXPECT_EQ(x1[0], 2.38e-4);
  EXPECT_EQ(error[0], 0.0);
  EXPECT_NEAR(x1[1], 2.38e-4, 1.4e-4 / 3.0 + 1e-12);  // R(-1000) is within 1/3 of the gap
}

TEST(Rosenbrock4, LeavesTheEntriesPastTheIntegratedOnes) {
  const auto f = [](double, const StateVector& x, StateVector& d) {
    d.fill(0.0);
    d[0] = -x[0];
  };
  StateVector x0{}, f0{}, x1{}, error{};
  x0 = {1.0, 7.0, 8.0};
  f(0.0, x0, f0);
  SmallMatrix jacobian(1, 1);
  jacobian(0, 0) = -1.0;
  Rosenbrock4Step(f, 1, 0.0, x0, f0, kAutonomous, jacobian, kNoneHeld, 0.1, x1, error);
  EXPECT_EQ(x1[1], 7.0);
  EXPECT_EQ(x1[2], 8.0);
  EXPECT_EQ(error[1], 0.0);
}

}  // namespace
}  // namespace hydroservo
