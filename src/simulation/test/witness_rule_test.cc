// The witness rule is the driver's: every stepper (dopri5, rk4, rosenbrock, bdf) lands a bouncing
// ball where the closed form says and is not recaptured by a witness exactly zero at a step's
// start.
//
// A ball on a floor, driven by the command as its acceleration (h'' = u): held on the floor
// while u <= 0, released the instant u > 0. Released by u = +1 until tau and pushed down by
// u = -1 after it, it flies h(t) = tau^2 / 2 + tau s - s^2 / 2 (s = t - tau) and lands at
// tau (2 + sqrt 2), where it stays. Its height witness is exactly 0 at the release.

#include <array>
#include <cmath>

#include <gtest/gtest.h>

#include "model/plant.h"
#include "model/plant_jacobian.h"
#include "simulation/command_law.h"
#include "simulation/plant_integrator.h"

namespace hydroservo {
namespace {

constexpr PlantMode kOnFloor = 1;
constexpr WitnessInfo kLands{"the ball lands", false, true};
constexpr WitnessInfo kLifts{"the command lifts the ball", true, false};
constexpr std::array<StateInfo, 2> kStates{
    {{"height_m", "m", 1e-12}, {"velocity_m_s", "m/s", 1e-12}}};

class BallOnFloor final : public Plant {
 public:
  std::string_view kind() const override { return "ball"; }
  std::span<const StateInfo> states() const override { return kStates; }
  std::span<const OutputInfo> outputs() const override { return {}; }
  PlantRanges ranges() const override { return {1.0, 1.0, 1.0, 1.0}; }
  void Derivatives(double, const StateVector& x, double command_v, PlantMode mode,
                   StateVector& dxdt) const override {
    dxdt[0] = mode == kOnFloor ? 0.0 : x[1];
    dxdt[1] = mode == kOnFloor ? 0.0 : command_v;
  }
  double Output(int, double, const StateVector&, PlantMode) const override { return 0.0; }
  void ShiftDerivativeForCommand(StateVector& dxdt, double old_v, double new_v,
                                 PlantMode mode) const override {
    if (mode != kOnFloor) dxdt[1] += new_v - old_v;
  }
  std::span<const WitnessInfo> witnesses(PlantMode mode) const override {
    return {mode == kOnFloor ? &kLifts : &kLands, 1};
  }
  double WitnessValue(int, const StateVector& x, double command_v, PlantMode mode) const override {
    return mode == kOnFloor ? -command_v : x[0];
  }
  double WitnessRate(int, const StateVector& x, PlantMode) const override { return x[1]; }
  PlantMode Reset(int, StateVector& x, PlantMode mode) const override {
    if (mode == kOnFloor) return 0;
    x[0] = 0.0, x[1] = 0.0;
    return kOnFloor;
  }
  PlantMode InitialMode(StateVector& x) const override { return x[0] <= 0.0 ? Reset(0, x, 0) : 0; }
  // The free mode's h'' = u: the implicit methods' Jacobian.
  PlantJacobian Linearize(double, const StateVector&, double) const override {
    PlantJacobian j{Eigen::MatrixXd::Zero(2, 2), Eigen::VectorXd::Zero(2)};
    j.a(0, 1) = 1.0;
    j.b(1) = 1.0;
    return j;
  }
  void RemoveFrictionSmoothing(PlantJacobian&, const StateVector&) const override {}
  void ValidateInitialState(const StateVector&) const override {}
  std::optional<StateProblem> CheckState(const StateVector&) const override { return {}; }
};

class LiftThenPush final : public ContinuousCommand {
 public:
  explicit LiftThenPush(double tau_s) : tau_s_(tau_s) {}
  double Command(double t_s, const StateVector&, PlantMode) const override {
    return t_s < tau_s_ ? 1.0 : -1.0;
  }
  void Derivatives(double, const StateVector&, PlantMode, StateVector&) const override {}

 private:
  double tau_s_;
};

constexpr std::array kMethods{SolverMethod::kDopri5, SolverMethod::kRk4, SolverMethod::kRosenbrock,
                              SolverMethod::kBdf};

SolverOptions LongSteps(SolverMethod method) {
  SolverOptions options;
  options.method = method;
  options.fixed_step_s = 2e-2;  // one rk4 step spans the whole bounce
  options.initial_step_s = 2e-2;
  options.max_steps = 10'000;
  return options;
}

StateVector Tolerances() {
  StateVector atol;
  atol.fill(1e-12);
  return atol;
}

TEST(WitnessRule, NoStepperRecapturesTheBallItJustReleased) {
  const double tau_s = 1e-3;
  const BallOnFloor ball;
  const LiftThenPush command(tau_s);
  for (SolverMethod method : kMethods) {
    PlantIntegrator integrator(ball, LongSteps(method), Tolerances(), StateVector{}, kStates.size(),
                               1e-2, {});
    ASSERT_NO_THROW(integrator.AdvanceTo(0.05, CommandLaw{0.0, &command}, true))
        << SolverName(method, false);
    EXPECT_EQ(integrator.mode(), kOnFloor) << SolverName(method, false);
    EXPECT_EQ(integrator.counters().spool_stop_events, 2)  // the release and the landing
        << SolverName(method, false);
  }
}

TEST(WitnessRule, EveryStepperLandsTheBallWhereTheClosedFormDoes) {
  const double tau_s = 1e-3;
  const double landing_s = tau_s * (2.0 + std::sqrt(2.0));
  const BallOnFloor ball;
  // Held commands, each over its own interval: a stage at an interval's end reads that
  // interval's command, not the next one's.
  const CommandLaw lift{1.0, nullptr}, push{-1.0, nullptr};
  for (SolverMethod method : kMethods) {
    const std::string name = SolverName(method, false);
    // Flight is a quadratic in t, which the one-step methods of order >= 2 integrate exactly;
    // bdf starts at order 1, its error held to the tolerances.
    const double height_tol_m = method == SolverMethod::kBdf ? 1e-11 : 1e-18;
    const double velocity_tol_m_s = method == SolverMethod::kBdf ? 1e-8 : 1e-15;
    PlantIntegrator integrator(ball, LongSteps(method), Tolerances(), StateVector{}, kStates.size(),
                               1e-2, {});
    integrator.AdvanceTo(tau_s, lift, true);
    const double t_s = 3e-3, s = t_s - tau_s;
    integrator.AdvanceTo(t_s, push, true);
    ASSERT_EQ(integrator.mode(), 0) << name;
    EXPECT_NEAR(integrator.state()[0], tau_s * tau_s / 2 + tau_s * s - s * s / 2, height_tol_m)
        << name;
    EXPECT_NEAR(integrator.state()[1], tau_s - s, velocity_tol_m_s) << name;
    integrator.AdvanceTo(landing_s - 1e-7, push, false);
    EXPECT_EQ(integrator.mode(), 0) << name;
    integrator.AdvanceTo(landing_s + 1e-7, push, false);
    EXPECT_EQ(integrator.mode(), kOnFloor) << name;
    EXPECT_EQ(integrator.counters().spool_stop_events, 2) << name;
  }
}

}  // namespace
}  // namespace hydroservo
