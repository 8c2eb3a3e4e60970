// The controllers beyond the paper's PD, each checked for what it is for.

#include "study/compare.h"

#include <cmath>

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>

#include "control/control_law.h"
#include "io/scenario_file.h"
#include "model/linearize.h"
#include "simulation/test/signal_rows.h"

namespace hydroservo {
namespace {

TEST(Controllers, EverySettlesOnTheStepWithinTheSupplyPressure) {
  const Scenario base = DefaultScenario();
  for (const ComparisonRow& r : CompareControllers(base, {"pd", "pid", "statefb", "smc", "fl"})) {
    EXPECT_NEAR(r.step.final_position_m, 0.039, 1e-3) << r.controller;
    EXPECT_LT(r.step.max_abs_load_pressure_pa,
              std::get<PlantParameters>(base.plant).supply_pressure_pa)
        << r.controller;
    EXPECT_LT(*r.press.max_tracking_error_m, 0.011) << r.controller;
  }
}

// Issue 25.9: the pd row ran the paper's gains (1000, 7.4) on a file that gives 400, 0.5, and its
// figure said "39 mm step" for a 10 mm one. The file's controller runs as given, labelled so; the
// others are designed and say it, each with its gains.
TEST(Compare, RunsTheFilesControllerAsGivenAndLabelsTheDesignedOnes) {
  Scenario base = DefaultScenario();
  MicrocontrollerPdOptions pd;
  pd.kp_v_per_m = 400;
  pd.kd_v_s_per_m = 0.5;
  base.controller = pd;
  base.reference = Reference::Step({0.0, 0.01, 0.0});
  const std::vector<ComparisonRow> rows = CompareControllers(base, {"pd", "pid"});
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].origin, "file");
  EXPECT_EQ(rows[0].gains.Find("kp_v_per_m"), 400.0);
  EXPECT_EQ(rows[0].gains.Find("kd_v_s_per_m"), 0.5);
  EXPECT_EQ(rows[1].origin, "designed");
  // The row is the file's run: the same metrics as simulating the file itself.
  const RunMetrics own = ComputeMetrics(Simulate(base).signals, base.reference, true);
  EXPECT_EQ(rows[0].step.final_position_m, own.final_position_m);
  EXPECT_EQ(rows[0].step_verdict, StepVerdict(own, true));
  EXPECT_EQ(DescribeStep(std::get<StepShape>(base.reference.shape()), 0.0),
            "a 10 mm step from 0 mm");
  EXPECT_EQ(DescribeStep({0.0, 0.05, 0.0}, 0.1),
            "a step to 50 mm from 100 mm (the piston's initial position; the reference's "
            "initial_m is 0 mm)");
}

// A press cycle's position loop is the file's PID until contact: its pd row (Ki = 0) ran the
// paper's PD where the file gave Kp 1000, Kd 0.5; with a Ki it is the pid row.
TEST(Compare, RunsAPressCyclesPositionPidAsTheFilesRow) {
  Scenario base = ParseScenario(
      "[plant]\nkind = \"two_chamber\"\n[external_force]\nkind = \"workpiece\"\n"
      "workpiece_position_m = 0.05\n[initial]\nposition_m = -0.05\ncap_pressure_pa = 1.828e6\n"
      "rod_pressure_pa = 3.0e6\n[controller]\nkind = \"press_cycle\"\nkd_v_s_per_m = 0.5\n",
      "press.toml");
  auto& cycle = std::get<PressCycleOptions>(base.controller);
  std::vector<ComparisonRow> rows = CompareControllers(base, {"pd", "pid"});
  EXPECT_EQ(rows[0].origin, "file");
  EXPECT_EQ(rows[0].gains.Find("kd_v_s_per_m"), 0.5);
  EXPECT_EQ(rows[1].origin, "designed");
  cycle.ki_v_per_m_s = 300.0;
  rows = CompareControllers(base, {"pd", "pid"});
  EXPECT_NE(rows[0].origin, "file");
  EXPECT_EQ(rows[1].origin, "file");
  EXPECT_EQ(rows[1].gains.Find("ki_v_per_m_s"), 300.0);
}

// Issue 25.12: on a 100 mm stroke the built-in 150 mm press stroke was refused, and the message
// named the user's reference. The motion is scaled to 80 % of the half stroke, the same in time.
TEST(Compare, FitsTheBuiltInMotionsToAShortStroke) {
  Scenario base = DefaultScenario();
  std::get<PlantParameters>(base.plant).half_stroke_m = 0.05;
  bool scaled = false;
  const PressStrokeShape shape = PressStrokeFor(base, &scaled);
  EXPECT_TRUE(scaled);
  EXPECT_NEAR(shape.start, -0.04, 1e-12);
  EXPECT_NEAR(shape.start + shape.approach_distance + shape.press_distance, 0.04, 1e-12);
  EXPECT_NEAR(shape.approach_distance / shape.approach_speed_per_s, 0.5, 1e-12);  // same timing
  const ValueRange r = PressStrokeRun(base).reference.Range(10.0);
  EXPECT_GE(r.low, -0.04 - 1e-12);
  EXPECT_LE(r.high, 0.04 + 1e-12);
  base.reference = Reference::Ramp({});  // no step of its own: the 39 mm one fits 50 mm
  EXPECT_NEAR(ComparisonStep(base).final, 0.025, 1e-12);
  EXPECT_NO_THROW(CompareControllers(base, {"pd"}));
  // From the outer end it steps inward, never by 0 mm.
  base.initial_state.Set("position_m", 0.05);
  EXPECT_NEAR(ComparisonStep(base).final, 0.05 - 0.039, 1e-12);
  bool full = true;
  PressStrokeFor(DefaultScenario(), &full);
  EXPECT_FALSE(full);
}

TEST(Controllers, IntegralActionRemovesTheSpringLoadsSteadyStateError) {
  // A spring of 1e4 N/m holds 390 N at 39 mm: the load pressure leaks C_tm P_L through the piston,
  // which the PD can only feed with a standing error; the PID's integral supplies the command.
  Scenario s = DefaultScenario();
  std::get<PlantParameters>(s.plant).spring_stiffness_n_per_m = 1e4;
  s.duration_s = 4.0;
  s.controller = ControllerFor("pd", s);
  const RunMetrics pd = ComputeMetrics(Simulate(s).signals, s.reference, true);
  s.controller = ControllerFor("pid", s);
  const RunMetrics pid = ComputeMetrics(Simulate(s).signals, s.reference, true);
  EXPECT_GT(*pd.steady_state_error_m, 2e-3);
  EXPECT_LT(std::abs(*pid.steady_state_error_m), 0.2 / 1023 * 2);  // two ADC counts
}

TEST(Controllers, ContinuousPidIntegratesItsTermWithThePlantAndMatchesAFastMicrocontroller) {
  // The continuous PID's integral is a state of the ODE; a microcontroller PID sampled at 10 kHz
  // without delay or quantization should follow it closely, spring load and all.
  Scenario s = DefaultScenario();
  std::get<PlantParameters>(s.plant).spring_stiffness_n_per_m = 1e4;
  s.duration_s = 3.0;
  s.sensor.adc_bits = 0;
  LawOptions law = DesignLaw(LawKind::kPid, std::get<PlantParameters>(s.plant));
  law.velocity_feedforward_v_s_per_m = 0.0;
  s.controller = ContinuousLawOptions{law};
  const SignalLog continuous = Simulate(s).signals;
  MicrocontrollerLawOptions fast{{1e-4, 0, 0, 0.0}, law, 0, false, FirmwareTarget::kHost, {}};
  s.controller = fast;
  const SignalLog sampled = Simulate(s).signals;
  double worst = 0.0;
  for (std::size_t i = 0; i < continuous.size(); ++i)
    worst = std::max(
        worst, std::abs(continuous.Column("position_m")[i] - sampled.Column("position_m")[i]));
  EXPECT_LT(worst, 2e-4);
  EXPECT_NEAR(continuous.Column("position_m").back(), 0.039,
              1e-4);  // the integral holds the spring
}

TEST(Controllers, StateFeedbackPlacesThePolesOfTheReducedModel) {
  const PlantParameters p;
  const LawOptions o = DesignLaw(LawKind::kStateFeedback, p);
  const Linearization lin = Linearize(p, {});
  const Eigen::Matrix3d a = lin.model.a.topLeftCorner(3, 3);
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  b(2) = lin.model.a(2, 3) * p.spool_gain_m_per_v();
  const Eigen::Matrix3d closed =
      a - b * Eigen::RowVector3d(o.kx_v_per_m, o.kv_v_s_per_m, o.kpl_v_per_pa);
  // Its eigenvalues in the coordinates z = T^-1 x, T = diag(1, 1, m / A): the same poles, from a
  // matrix whose entries span a few decades rather than 13 (the unscaled solve errs by 3e-4).
  const Eigen::Vector3d t(1.0, 1.0, p.mass_kg / p.piston_area_m2);
  Eigen::EigenSolver<Eigen::Matrix3d> e(t.cwiseInverse().asDiagonal() * closed * t.asDiagonal());
  std::vector<std::complex<double>> poles(e.eigenvalues().data(), e.eigenvalues().data() + 3);
  std::sort(poles.begin(), poles.end(), [](auto x, auto y) { return x.imag() < y.imag(); });
  EXPECT_LT(std::abs(poles[0] - std::complex<double>(-300, -300)), 1e-6 * 424);
  EXPECT_LT(std::abs(poles[1] - std::complex<double>(-20, 0)), 1e-6 * 20);
  EXPECT_LT(std::abs(poles[2] - std::complex<double>(-300, 300)), 1e-6 * 424);
}

TEST(Controllers, VelocityFeedforwardCutsTheFollowingError) {
  // On the press stroke a P-type loop lags by v / (Kp K_v); the feedforward 1 / K_v removes most.
  const Scenario base = DefaultScenario();
  Scenario s = base;
  const PressStrokeShape shape;
  s.reference = Reference::PressStroke(shape);
  s.initial_state.Set("position_m", shape.start);
  s.duration_s = 6.0;
  MicrocontrollerLawOptions o = std::get<MicrocontrollerLawOptions>(ControllerFor("pid", base));
  o.law.ki_v_per_m_s = 0.0;
  const double with = [&] {
    s.controller = o;
    return *ComputeMetrics(Simulate(s).signals, s.reference, true).rms_tracking_error_m;
  }();
  o.law.velocity_feedforward_v_s_per_m = 0.0;
  s.controller = o;
  const double without =
      *ComputeMetrics(Simulate(s).signals, s.reference, true).rms_tracking_error_m;
  EXPECT_LT(with, without / 5.0);
}

TEST(Controllers, AntiWindupKeepsTheSaturatedStepFromOvershooting) {
  Scenario s = DefaultScenario();
  s.duration_s = 2.0;
  MicrocontrollerLawOptions o = std::get<MicrocontrollerLawOptions>(ControllerFor("pid", s));
  o.law.velocity_feedforward_v_s_per_m = 0.0;
  const auto overshoot = [&](AntiWindup aw) {
    o.law.anti_windup = aw;
    s.controller = o;
    return *ComputeMetrics(Simulate(s).signals, s.reference, true).overshoot_percent;
  };
  const double none = overshoot(AntiWindup::kNone);
  EXPECT_GT(none, 10.0);  // the integral charged through 0.28 s of saturation
  EXPECT_LT(overshoot(AntiWindup::kClamping), none / 4);
  EXPECT_LT(overshoot(AntiWindup::kBackCalculation), none / 4);
}

TEST(Controllers, FeedbackLinearizationTracksARampAtTheWantedSpeed) {
  // Continuous, on the true states: the orifice inversion makes the speed the wanted one, so a
  // 50 mm/s ramp is followed with the error of the outer loop only.
  Scenario s = DefaultScenario();
  s.controller = ContinuousLawOptions{
      DesignLaw(LawKind::kFeedbackLinearization, std::get<PlantParameters>(s.plant))};
  s.reference = Reference::Ramp({0.0, 0.05, 0.1, 0.06});
  s.duration_s = 1.5;
  const SignalLog log = Simulate(s).signals;
  for (const SignalRow& r : Rows(log)) {
    if (r.t_s > 0.4 && r.t_s < 1.2) {
      ASSERT_NEAR(r.velocity_m_s, 0.05, 0.002) << r.t_s;
    }
  }
  EXPECT_NEAR(log.Column("position_m").back(), 0.06, 2e-4);
}

}  // namespace
}  // namespace hydroservo
