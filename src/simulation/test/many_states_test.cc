// A run of more states than the old cap of 8, through the hybrid driver by every method, against
// the closed form; and no stepper reads or writes the entries past the run's state count.
//
// The plant is a chain of kChain equal first-order lags, x_0' = -lambda x_0 and
// x_i' = lambda (x_{i-1} - x_i), from x_0(0) = 1: x_i(t) = (lambda t)^i / i! e^(-lambda t) (the
// Poisson probabilities). A continuous controller's state after it integrates the last lag,
// z' = x_{kChain-1}: z(t) = (1 - sum_{i<kChain} x_i(t)) / lambda, the Erlang distribution's. The
// entries past the kChain + 1 integrated ones hold a NaN sentinel: a stepper that computes on them
// turns the run non-finite, one that writes them changes their bits.

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include <gtest/gtest.h>

#include "model/autodiff_jacobian.h"
#include "model/plant.h"
#include "model/plant_jacobian.h"
#include "simulation/command_law.h"
#include "simulation/plant_integrator.h"
#include "simulation/solver_options.h"

namespace hydroservo {
namespace {

constexpr int kChain = 12;
constexpr std::size_t kIntegrated = kChain + 1;  // the chain and the controller's integral
constexpr double kLambdaPerS = 50.0;
constexpr std::uint64_t kSentinelBits = 0x7ff8'dead'beef'0001;  // a quiet NaN with a payload

static_assert(kIntegrated > 8 && kIntegrated < kMaxStates);

constexpr std::array<StateInfo, kChain> kStates = [] {
  std::array<StateInfo, kChain> s{};
  for (StateInfo& i : s) i = {"lag", "1", 1e-10};
  return s;
}();

class LagChain final : public Plant {
 public:
  std::string_view kind() const override { return "lag_chain"; }
  std::span<const StateInfo> states() const override { return kStates; }
  std::span<const OutputInfo> outputs() const override { return {}; }
  PlantRanges ranges() const override { return {1.0, 1.0, 1.0, 1.0}; }
  void Derivatives(double, const StateVector& x, double command_v, PlantMode,
                   StateVector& dxdt) const override {
    Rhs(x.data(), command_v, dxdt.data());
  }
  double Output(int, double, const StateVector&, PlantMode) const override { return 0.0; }
  void ShiftDerivativeForCommand(StateVector& dxdt, double old_v, double new_v,
                                 PlantMode) const override {
    dxdt[0] += kLambdaPerS * (new_v - old_v);
  }
  std::span<const WitnessInfo> witnesses(PlantMode) const override { return {}; }
  double WitnessValue(int, const StateVector&, double, PlantMode) const override { return 1.0; }
  double WitnessRate(int, const StateVector&, PlantMode) const override { return 0.0; }
  PlantMode Reset(int, StateVector&, PlantMode mode) const override { return mode; }
  PlantMode InitialMode(StateVector&) const override { return 0; }
  PlantJacobian Linearize(double, const StateVector& x, double command_v) const override {
    return JacobianByAutoDiff<kChain>(
        x, command_v, [](const auto* xa, const auto& u, auto* dx) { Rhs(xa, u, dx); });
  }
  void RemoveFrictionSmoothing(PlantJacobian&, const StateVector&) const override {}
  void ValidateInitialState(const StateVector&) const override {}
  std::optional<StateProblem> CheckState(const StateVector&) const override { return {}; }

 private:
  // The command drives the first lag (0 in these runs): rosenbrock and bdf see a continuous law.
  template <class T>
  static void Rhs(const T* x, const T& u, T* dxdt) {
    dxdt[0] = kLambdaPerS * (u - x[0]);
    for (int i = 1; i < kChain; ++i) dxdt[i] = kLambdaPerS * (x[i - 1] - x[i]);
  }
};

// Command 0; its state, after the plant's, integrates the chain's last lag.
class IntegralOfLastLag final : public ContinuousCommand {
 public:
  double Command(double, const StateVector&, PlantMode) const override { return 0.0; }
  void Derivatives(double, const StateVector& x, PlantMode, StateVector& dxdt) const override {
    dxdt[kChain] = x[kChain - 1];
  }
};

std::array<double, kIntegrated> ClosedForm(double t_s) {
  std::array<double, kIntegrated> x{};
  const double lt = kLambdaPerS * t_s;
  double term = std::exp(-lt), sum = 0.0;
  for (int i = 0; i < kChain; ++i) {
    x[static_cast<std::size_t>(i)] = term;
    sum += term;
    term *= lt / (i + 1);
  }
  x[kChain] = (1.0 - sum) / kLambdaPerS;
  return x;
}

TEST(ManyStates, TheAutoDiffJacobianOfTwelveStatesIsTheChains) {
  const LagChain plant;
  StateVector x{};
  for (int i = 0; i < kChain; ++i) x[static_cast<std::size_t>(i)] = 0.1 * i;
  const PlantJacobian j = plant.Linearize(0.0, x, 0.3);
  ASSERT_EQ(j.a.rows(), kChain);
  for (int r = 0; r < kChain; ++r) {
    for (int c = 0; c < kChain; ++c) {
      const double expected = r == c ? -kLambdaPerS : (c == r - 1 ? kLambdaPerS : 0.0);
      EXPECT_EQ(j.a(r, c), expected) << r << ", " << c;
    }
    EXPECT_EQ(j.b(r), r == 0 ? kLambdaPerS : 0.0) << r;
  }
}

// Each method's largest error against the closed form on the 5 ms grid, per entry, and whether
// every output and the final state kept the sentinel's bits past the integrated entries.
struct RunCheck {
  double worst_error = 0.0;
  double final_integral = 0.0;
  bool sentinel_kept = true;
  long outputs = 0;
};

RunCheck RunChain(SolverMethod method) {
  const LagChain plant;
  const IntegralOfLastLag controller;
  SolverOptions options;
  options.method = method;
  options.relative_tolerance = 1e-8;
  options.fixed_step_s = 1e-4;
  StateVector atol{}, x0{};
  const double sentinel = std::bit_cast<double>(kSentinelBits);
  for (std::size_t i = 0; i < kMaxStates; ++i) {
    atol[i] = i < kIntegrated ? 1e-11 : sentinel;
    x0[i] = i < kIntegrated ? 0.0 : sentinel;
  }
  x0[0] = 1.0;
  RunCheck check;
  const auto keeps_sentinel = [](const StateVector& x) {
    for (std::size_t i = kIntegrated; i < kMaxStates; ++i)
      if (std::bit_cast<std::uint64_t>(x[i]) != kSentinelBits) return false;
    return true;
  };
  const auto sink = [&](double t_s, const StateVector& x, PlantMode, const CommandLaw&) {
    const std::array<double, kIntegrated> exact = ClosedForm(t_s);
    for (std::size_t i = 0; i < kIntegrated; ++i)
      check.worst_error = std::max(check.worst_error, std::abs(x[i] - exact[i]));
    check.sentinel_kept = check.sentinel_kept && keeps_sentinel(x);
    ++check.outputs;
  };
  PlantIntegrator integrator(plant, options, atol, x0, kIntegrated, 5e-3, sink);
  integrator.AdvanceTo(0.4, CommandLaw{0.0, &controller}, true);
  integrator.EmitPending(CommandLaw{0.0, &controller});
  check.sentinel_kept = check.sentinel_kept && keeps_sentinel(integrator.state());
  check.final_integral = integrator.state()[kChain];
  return check;
}

TEST(ManyStates, EveryMethodIntegratesThirteenStatesToTheClosedFormAndLeavesTheRestUntouched) {
  // The lags peak at 0.1 to 1; the integral reaches 0.0195 of its 0.02 limit by 0.4 s.
  // Tolerances atol 1e-11, rtol 1e-8: a few local tolerances of global error (rk4 at
  // lambda h = 0.005 is far below it).
  for (SolverMethod method :
       {SolverMethod::kDopri5, SolverMethod::kRk4, SolverMethod::kRosenbrock, SolverMethod::kBdf}) {
    const RunCheck check = RunChain(method);
    const std::string name = SolverName(method, false);
    EXPECT_EQ(check.outputs, 81) << name;
    EXPECT_LT(check.worst_error, 1e-7) << name;
    EXPECT_NEAR(check.final_integral, ClosedForm(0.4)[kChain], 1e-7) << name;
    EXPECT_GT(check.final_integral, 0.019) << name;  // the last lag filled: the chain moved
    EXPECT_TRUE(check.sentinel_kept) << name;
  }
}

}  // namespace
}  // namespace hydroservo
