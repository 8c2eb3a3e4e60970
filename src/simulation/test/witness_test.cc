// Witnesses at a step's start: one exactly zero where a reset left it does not trigger there.
//
// A ball on a floor, driven by the command as its acceleration (h'' = u): held on the floor
// while u <= 0, released the instant u > 0. Released by u = +1 until tau and then pushed down by
// u = -1, it rises and lands again at tau (2 + sqrt 2), where it stays. Its height witness is
// exactly 0 at the release, and the step that spans the whole bounce ends below the floor:
// locating that crossing from the step's start recaptured the ball at the release instant, whose
// command released it again, and the run made no progress.

#include <array>
#include <cmath>

#include <gtest/gtest.h>

#include "model/plant.h"
#include "model/plant_jacobian.h"
#include "simulation/command_law.h"
#include "simulation/plant_integrator.h"
#include "simulation/simulation_error.h"

namespace hydroservo {
namespace {

constexpr PlantMode kOnFloor = 1;
constexpr WitnessInfo kLands{"the ball lands", false, true};
constexpr WitnessInfo kLifts{"the command lifts the ball", true, false};
constexpr std::array<StateInfo, 2> kStates{
    {{"height_m", "m", 1e-9}, {"velocity_m_s", "m/s", 1e-9}}};

class BallOnFloor final : public Plant {
 public:
  std::string_view kind() const override { return "ball"; }
  std::span<const StateInfo> states() const override { return kStates; }
  std::span<const OutputInfo> outputs() const override { return {}; }
  PlantRanges ranges() const override { return {1.0, 1.0, 1.0, 1.0}; }
  void Derivatives(double, const StateVector& x, double command_v, PlantMode mode,
                   StateVector& dxdt) const override {
    dxdt.fill(0.0);
    if (mode == kOnFloor) return;
    dxdt[0] = x[1];
    dxdt[1] = command_v;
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
  PlantJacobian Linearize(double, const StateVector&, double) const override { return {}; }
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

TEST(Witness, ExactlyZeroAtTheStepsStartDoesNotRecaptureTheReleasedBall) {
  const double tau_s = 1e-3;
  const BallOnFloor ball;
  const LiftThenPush command(tau_s);
  for (SolverMethod method : {SolverMethod::kRk4, SolverMethod::kDopri5}) {
    SolverOptions options;
    options.method = method;
    options.fixed_step_s = 2e-2;  // one rk4 step spans the whole bounce
    options.initial_step_s = 2e-2;
    options.max_steps = 10'000;
    StateVector atol;
    atol.fill(1e-9);
    // Outputs 10 ms apart: a step is not cut before the bounce ends.
    PlantIntegrator integrator(ball, options, atol, StateVector{}, kStates.size(), 1e-2, {});
    ASSERT_NO_THROW(integrator.AdvanceTo(0.05, CommandLaw{0.0, &command}, true))
        << SolverName(method, false);
    EXPECT_EQ(integrator.time_s(), 0.05);
    EXPECT_EQ(integrator.mode(), kOnFloor);
    EXPECT_EQ(integrator.counters().spool_stop_events, 2);  // the release and the landing
  }
}

}  // namespace
}  // namespace hydroservo
