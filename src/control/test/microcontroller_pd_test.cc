#include "control/microcontroller_pd.h"

#include <cmath>

#include <gtest/gtest.h>

#include "control/continuous_law_controller.h"
#include "control/continuous_pd.h"
#include "control/sampled_law.h"
#include "model/load_pressure_plant.h"

namespace hydroservo {
namespace {

// The paper's PD as the microcontroller runs it: the sampled PID with Ki = 0.
struct Pd {
  explicit Pd(const MicrocontrollerPdOptions& o)
      : law(AsLaw(o), nullptr, 5e6, layout), state(layout.initial()) {}
  double Sample(double reference_m, double measured_m) {
    return law.Sample(state, {reference_m, 0.0, 0.0}, measured_m, 0.0);
  }
  DiscreteStateLayout layout;
  SampledLaw law;
  DiscreteState state;
};

TEST(MicrocontrollerPd, DelayLineShiftsTheCommandByWholeSamples) {
  MicrocontrollerPdOptions o;
  o.delay_samples = 2;
  o.dac_bits = 0;
  o.kd_v_s_per_m = 0.0;
  Pd s(o);
  // Errors 1, 2, 3, 4 mm give 1, 2, 3, 4 V, each applied two samples later.
  const double expected[] = {0.0, 0.0, 1.0, 2.0};
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(s.Sample(1e-3 * (k + 1), 0.0), expected[k], 1e-12);
}

TEST(MicrocontrollerPd, FilteredDifferenceConvergesToTheSlopeOfARamp) {
  MicrocontrollerPdOptions o;
  o.delay_samples = 0;
  o.dac_bits = 0;
  o.kp_v_per_m = 0.0;
  o.kd_v_s_per_m = 1.0;
  o.output_limit_v = 100.0;
  Pd s(o);
  double u = 0.0;
  // Position ramp at 0.05 m/s; after many filter time constants u = -Kd v.
  for (int k = 0; k < 200; ++k) u = s.Sample(0.0, 0.05 * k * o.sample_period_s);
  EXPECT_NEAR(u, -0.05, 1e-12);
  // One time constant after a velocity step the filter has covered 1 - 1/e of it.
  Pd fresh(o);
  const int n = 5;  // tau / T
  for (int k = 0; k <= n + 1; ++k) u = fresh.Sample(0.0, 0.05 * k * 1e-3);
  EXPECT_NEAR(-u / 0.05, 1.0 - std::exp(-1.0 - 1e-3 / 0.005), 1e-9);
}

TEST(MicrocontrollerPd, PwmLevelsIncludeZeroAndTheLimits) {
  const MicrocontrollerPdOptions o;  // 10 bits: 1023 steps of 10 V / 1023 per direction
  const double step = 10.0 / 1023.0;
  ASSERT_EQ(PwmStepVolts(o.dac_bits, o.output_limit_v), step);
  const auto QuantizeCommand = [](const MicrocontrollerPdOptions& pd, double u) {
    return QuantizeVolts(pd.output_limit_v, PwmStepVolts(pd.dac_bits, pd.output_limit_v), u);
  };
  EXPECT_EQ(QuantizeCommand(o, 0.0), 0.0);
  EXPECT_EQ(QuantizeCommand(o, 25.0), 10.0);
  EXPECT_EQ(QuantizeCommand(o, -25.0), -10.0);
  EXPECT_NEAR(QuantizeCommand(o, 0.6 * step), step, 1e-15);
  EXPECT_EQ(QuantizeCommand(o, 0.4 * step), 0.0);
  for (double u = -10; u <= 10; u += 0.0123)
    EXPECT_LE(std::abs(QuantizeCommand(o, u) - u), 0.5 * step + 1e-12);
}

TEST(MicrocontrollerPd, ValidationNamesTheField) {
  MicrocontrollerPdOptions o;
  o.sample_period_s = 0.0;
  EXPECT_THROW(o.Validate(), std::invalid_argument);
  o = {};
  o.kd_v_s_per_m = -1;
  EXPECT_THROW(o.Validate(), std::invalid_argument);
  ContinuousPdOptions c;
  c.output_limit_v = 0;
  EXPECT_THROW(c.Validate(), std::invalid_argument);
}

TEST(ContinuousPd, SaturatesAndActsOnTheMeasuredVelocity) {
  // The continuous PD is the continuous PID with Ki = 0, with no state of its own.
  LawOptions pd;
  pd.ki_v_per_m_s = 0.0;
  const LoadPressurePlant plant(ParameterSet("paper-5.2"));
  const ContinuousLawController c(pd, plant, nullptr);
  EXPECT_TRUE(c.continuous_states().empty());
  const auto command = [&](double reference_m, double velocity_m_s) {
    const StateVector x{0.0, velocity_m_s};
    return c.Command({reference_m, 0.0, 0.0}, PlantSignals{&plant, 0.0, &x, kSpoolFree}, {});
  };
  EXPECT_EQ(command(0.039, 0.0), 10.0);
  EXPECT_NEAR(command(0.001, 0.05), 1000 * 0.001 - 7.4 * 0.05, 1e-12);
}

}  // namespace
}  // namespace hydroservo
