#include "control/press_cycle_controller.h"

#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "control/microcontroller_pd.h"
#include "model/plant_jacobian.h"

namespace hydroservo {
namespace {

// A plant whose signals the test sets by hand: the states are the signals, nothing moves.
class FakePlant final : public Plant {
 public:
  explicit FakePlant(bool has_pressures) : has_pressures_(has_pressures) {}
  std::string_view kind() const override {
    return has_pressures_ ? "fake_press" : "fake_symmetric";
  }
  std::span<const StateInfo> states() const override {
    static constexpr std::array<StateInfo, 4> kWith{{{"position_m", "m", 1e-6},
                                                     {"velocity_m_s", "m/s", 1e-6},
                                                     {"cap_pressure_pa", "Pa", 1.0},
                                                     {"rod_pressure_pa", "Pa", 1.0}}};
    static constexpr std::array<StateInfo, 3> kWithout{{{"position_m", "m", 1e-6},
                                                        {"velocity_m_s", "m/s", 1e-6},
                                                        {"load_pressure_pa", "Pa", 1.0}}};
    if (has_pressures_) return kWith;
    return kWithout;
  }
  std::span<const OutputInfo> outputs() const override { return {}; }
  PlantRanges ranges() const override { return {0.1, 10e6, 10.0, 5e-4}; }
  void Derivatives(double, const StateVector&, double, PlantMode,
                   StateVector& dxdt) const override {
    dxdt.fill(0.0);
  }
  double Output(int, double, const StateVector&, PlantMode) const override { return 0.0; }
  void ShiftDerivativeForCommand(StateVector&, double, double, PlantMode) const override {}
  std::span<const WitnessInfo> witnesses(PlantMode) const override { return {}; }
  double WitnessValue(int, const StateVector&, double, PlantMode) const override { return 1.0; }
  double WitnessRate(int, const StateVector&, PlantMode) const override { return 0.0; }
  PlantMode Reset(int, StateVector&, PlantMode mode) const override { return mode; }
  PlantMode InitialMode(StateVector&) const override { return 0; }
  PlantJacobian Linearize(double, const StateVector&, double) const override { return {}; }
  void RemoveFrictionSmoothing(PlantJacobian&, const StateVector&) const override {}
  void ValidateInitialState(const StateVector&) const override {}
  std::optional<StateProblem> CheckState(const StateVector&) const override { return {}; }

 private:
  bool has_pressures_;
};

constexpr PistonAreas kAreas{1.2566370614359172e-3, 7.65763209312512e-4};  // 40 mm bore, 25 mm rod
constexpr double kT = 1e-3;

// Ideal sensors, no delay, no PWM: the controller's arithmetic alone.
PressCycleOptions Exact() {
  PressCycleOptions o;
  o.delay_samples = 0;
  o.dac_bits = 0;
  return o;
}
PotentiometerOptions AnalogPotentiometer() {
  PotentiometerOptions p;
  p.adc_bits = 0;
  return p;
}
PressureTransducerOptions AnalogTransducers() {
  PressureTransducerOptions p;
  p.adc_bits = 0;
  return p;
}

// The controller on the fake plant, with the signals set per sample.
struct Rig {
  explicit Rig(const PressCycleOptions& o,
               const PressureTransducerOptions& transducers = AnalogTransducers())
      : plant(true),
        controller(o, AnalogPotentiometer(), transducers, plant.ranges(), kAreas, plant),
        state(controller.InitialState()) {
    x.fill(0.0);
  }
  // One sample with the piston at x_m and a cap pressure giving the piston force force_n (the
  // rod chamber at 1 MPa).
  double Step(double x_m, double force_n, double reference_m = 0.08) {
    x[0] = x_m;
    x[3] = 1e6;
    x[2] = (force_n + kAreas.rod_side_m2 * x[3]) / kAreas.cap_m2;
    const double u = controller.Sample(k, {reference_m, 0.0, 0.0}, {&plant, k * kT, &x, 0}, state);
    ++k;
    return u;
  }
  FakePlant plant;
  PressCycleController controller;
  DiscreteState state;
  StateVector x;
  long k = 0;
};

TEST(PressCycle, EstimatesThePistonForceFromBothChambers) {
  Rig rig(Exact());
  rig.x[0] = 0.0;
  rig.x[2] = 4e6;
  rig.x[3] = 2e6;
  rig.controller.Sample(0, {0.0, 0.0, 0.0}, {&rig.plant, 0.0, &rig.x, 0}, rig.state);
  EXPECT_NEAR(rig.controller.measured_force_n(rig.state),
              4e6 * kAreas.cap_m2 - 2e6 * kAreas.rod_side_m2, 1e-9);
}

TEST(PressCycle, PressesOnceTheForcePassesTheContactThreshold) {
  const PressCycleOptions o = Exact();
  Rig rig(o);
  rig.Step(0.02, 0.0);
  rig.Step(0.03, o.contact_force_n - 1.0);  // just below: still approaching
  EXPECT_EQ(rig.controller.mode(rig.state), PressMode::kApproach);
  rig.Step(0.03, o.contact_force_n + 1.0);
  EXPECT_EQ(rig.controller.mode(rig.state), PressMode::kPress);
  // The force loop now runs: a position far past the press position changes nothing but the
  // force error does.
  const double u1 = rig.Step(0.05, 3000.0);
  const double u2 = rig.Step(0.05, 3100.0);
  EXPECT_NEAR(u1 - u2, o.force_kp_v_per_n * 100.0 - o.force_ki_v_per_n_s * 2000.0 * kT, 1e-12);
  EXPECT_EQ(rig.controller.mode(rig.state), PressMode::kPress);
}

TEST(PressCycle, PressesOnceThePositionReachesThePressPosition) {
  const PressCycleOptions o = Exact();
  Rig rig(o);
  rig.Step(o.press_position_m - 1e-4, 0.0);
  EXPECT_EQ(rig.controller.mode(rig.state), PressMode::kApproach);
  rig.Step(o.press_position_m, 0.0);  // no force at all: a soft or missing workpiece
  EXPECT_EQ(rig.controller.mode(rig.state), PressMode::kPress);
}

TEST(PressCycle, DwellStartsInTheBandAndLastsDwellS) {
  PressCycleOptions o = Exact();
  o.dwell_s = 0.02;
  Rig rig(o);
  rig.Step(0.05, 2000.0);  // press
  rig.Step(0.05, o.press_force_n - o.dwell_band_n - 1.0);
  EXPECT_EQ(rig.controller.mode(rig.state), PressMode::kPress);
  EXPECT_FALSE(rig.controller.dwell_start_s(rig.state));
  const long start = rig.k;
  rig.Step(0.05, o.press_force_n - o.dwell_band_n);  // on the band's edge: in
  EXPECT_EQ(rig.controller.mode(rig.state), PressMode::kDwell);
  ASSERT_TRUE(rig.controller.dwell_start_s(rig.state));
  EXPECT_NEAR(*rig.controller.dwell_start_s(rig.state), start * kT, 1e-15);
  // Leaving the band (an overshoot) neither ends nor restarts the dwell.
  rig.Step(0.05, o.press_force_n + 3.0 * o.dwell_band_n);
  while (rig.k < start + 20) {
    rig.Step(0.05, o.press_force_n);
    ASSERT_EQ(rig.controller.mode(rig.state), PressMode::kDwell) << rig.k;
  }
  EXPECT_NEAR(*rig.controller.dwell_start_s(rig.state), start * kT, 1e-15);
  rig.Step(0.05, o.press_force_n);  // sample start + 20: 20 ms after the start
  EXPECT_EQ(rig.controller.mode(rig.state), PressMode::kReturn);
}

TEST(PressCycle, ReturnsAlongARampToTheReturnPosition) {
  PressCycleOptions o = Exact();
  o.dwell_s = 0.0;
  o.ki_v_per_m_s = 0.0;
  o.kd_v_s_per_m = 0.0;
  o.return_speed_m_s = 0.1;
  o.return_position_m = 0.04;
  Rig rig(o);
  rig.Step(0.05, 2000.0);
  const double u_switch = rig.Step(0.05, o.press_force_n);  // in the band, dwell 0: return
  ASSERT_EQ(rig.controller.mode(rig.state), PressMode::kReturn);
  // With the piston held at 0.05 m the reference falls 0.1 mm per sample: u = u_switch - Kp r'(t).
  for (int n = 1; n <= 100; ++n) {
    const double u = rig.Step(0.05, 0.0);
    const double reference_m = std::max(0.05 - 0.1 * n * kT, o.return_position_m);
    ASSERT_NEAR(u, std::clamp(u_switch + o.kp_v_per_m * (reference_m - 0.05), -10.0, 10.0), 1e-9)
        << n;
  }
  // At the return position with the ramp done the command is the one held at the switch.
  EXPECT_NEAR(rig.Step(o.return_position_m, 0.0), u_switch, 1e-9);
  EXPECT_EQ(rig.controller.mode(rig.state), PressMode::kReturn);
}

TEST(PressCycle, BumplessTransferAtEachSwitch) {
  PressCycleOptions o;  // the default PWM (10 bits) and one sample of delay; analog sensors
  o.dwell_s = 0.01;
  Rig rig(o);
  const double pwm_step_v = PwmStepVolts(o.dac_bits, o.output_limit_v);
  // Approach: the piston at 20 mm/s, 3 mm behind its reference; the command near 2.9 V.
  double x_m = 0.03;
  for (int n = 0; n < 50; ++n) {
    x_m += 2e-5;
    rig.Step(x_m, 0.0, x_m + 0.003);
  }
  // With one sample of delay the command applied at sample k + 1 is the one computed at k.
  const double before_contact = rig.Step(x_m, 1600.0, x_m + 0.003);  // contact detected here
  ASSERT_EQ(rig.controller.mode(rig.state), PressMode::kPress);
  const double at_contact = rig.Step(x_m, 1700.0);
  EXPECT_LE(std::abs(at_contact - before_contact), pwm_step_v);
  // The force PI's terms alone would have jumped to Kp_F (5000 - 1600) = 1.7 V: >100 PWM steps.
  EXPECT_GT(std::abs(o.force_kp_v_per_n * (o.press_force_n - 1600.0) - before_contact),
            100 * pwm_step_v);
  // The force rises into the band, the dwell runs out, the return starts with the piston at rest.
  double before_return = 0.0;
  for (double f = 1800.0; rig.controller.mode(rig.state) != PressMode::kReturn;
       f = std::min(f + 200.0, o.press_force_n))
    before_return = rig.Step(x_m, f);
  const double at_return = rig.Step(x_m, o.press_force_n);
  EXPECT_LE(std::abs(at_return - before_return), pwm_step_v);
  // The return's PID alone, on a ramp starting at the piston, would have started from 0 V.
  EXPECT_GT(std::abs(before_return), 20 * pwm_step_v);
}

TEST(PressCycle, RefusesAPlantWithoutChamberPressures) {
  const FakePlant symmetric(false);
  try {
    PressCycleController c(PressCycleOptions{}, {}, {}, symmetric.ranges(), kAreas, symmetric);
    FAIL() << "accepted a plant without chamber pressures";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "controller kind press_cycle estimates the piston force from the chamber pressures "
              "cap_pressure_pa and rod_pressure_pa, which the fake_symmetric plant lacks: it "
              "needs [plant] kind = \"two_chamber\"");
  }
}

TEST(PressCycle, ValidationNamesEachKeyAndRule) {
  const auto message = [](auto change) -> std::string {
    PressCycleOptions o;
    change(o);
    try {
      o.Validate();
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(message([](PressCycleOptions&) {}), "");
  EXPECT_EQ(message([](PressCycleOptions& o) { o.contact_force_n = 6000.0; }),
            "controller contact_force_n = 6000 must be below press_force_n = 5000: the press "
            "starts on the way up to the setpoint");
  EXPECT_EQ(message([](PressCycleOptions& o) { o.force_kp_v_per_n = 0.0; }),
            "controller force_kp_v_per_n = 0 must be > 0");
  EXPECT_EQ(message([](PressCycleOptions& o) { o.force_ki_v_per_n_s = -1.0; }),
            "controller force_ki_v_per_n_s = -1 must be >= 0");
  EXPECT_EQ(message([](PressCycleOptions& o) { o.dwell_s = -0.1; }),
            "controller dwell_s = -0.1 must be >= 0");
  EXPECT_EQ(message([](PressCycleOptions& o) { o.dwell_band_n = 0.0; }),
            "controller dwell_band_n = 0 must be > 0");
  EXPECT_EQ(message([](PressCycleOptions& o) { o.return_speed_m_s = 0.0; }),
            "controller return_speed_m_s = 0 must be > 0");
  EXPECT_EQ(message([](PressCycleOptions& o) { o.sample_period_s = 0.0; }),
            "controller sample_period_s = 0 must be > 0");
  const FakePlant plant(true);
  PressCycleOptions o;
  o.return_position_m = 0.2;
  try {
    PressCycleController c(o, {}, {}, plant.ranges(), kAreas, plant);
    FAIL() << "accepted a return position outside the stroke";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "controller return_position_m = 0.2 must lie inside the stroke (-0.1, 0.1) m");
  }
}

}  // namespace
}  // namespace hydroservo
