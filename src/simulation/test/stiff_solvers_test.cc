// Differential tests of the stiff methods, CVODE's BDF and rosenbrock: on the stiff
// corners (mass 1e-6 kg, bulk modulus 1e13 Pa) against dopri5, whose steps the stiffness forces
// far below what its tolerances need (so it is accurate there, only slow), and against a fixed
// small-step rk4; on the default scenario and the two-chamber press against dopri5; the
// spool-stop event against dopri5's; and what "auto" chooses.
//
// Tolerances: all solvers run at the default ones (position 1e-7 m, rtol 1e-6). A local error
// per step within tolerance adds up over a run's steps, and the global error is typically a
// few local tolerances: 1e-6 m (ten position tolerances, two hundredths of an ADC count of
// 0.196 mm) is the stated bound. A missed or late event, a Jacobian that breaks Newton or a
// command held over the wrong interval is off by millimetres.

#include <algorithm>
#include <cmath>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "io/scenario_file.h"
#include "simulation/simulator.h"

namespace hydroservo {
namespace {

constexpr double kPositionBoundM = 1e-6;

Scenario Build(const std::string& plant, const std::string& controller, double duration_s,
               const std::string& solver, double output_step_s = 1e-3) {
  const std::string text = fmt::format(
      "[plant]\n{}\n[controller]\n{}\n[simulation]\nduration_s = {}\noutput_step_s = {}\n"
      "[solver]\n{}\n",
      plant, controller, duration_s, output_step_s, solver);
  return ParseScenario(text, "stiff_test.toml");
}

double MaxGap(const SignalLog& a, const SignalLog& b, const std::string& column, double* at_s) {
  EXPECT_EQ(a.size(), b.size());
  double gap = 0.0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
    const double d = std::abs(a.Column(column)[i] - b.Column(column)[i]);
    if (d > gap) gap = d, *at_s = a.Column("t_s")[i];
  }
  return gap;
}

// The scenario under test runs the method it asks for and agrees with the reference.
void ExpectAgree(const Scenario& tested, const Scenario& reference, double bound_m) {
  const SimulationResult r_tested = Simulate(tested);
  const SimulationResult r_ref = Simulate(reference);
  ASSERT_EQ(r_tested.counters.method, tested.solver.method);
  double at_s = 0.0;
  EXPECT_LT(MaxGap(r_tested.signals, r_ref.signals, "position_m", &at_s), bound_m)
      << "largest at t = " << at_s;
  // The run moved: 39 mm asked, so a run stuck at rest cannot pass by agreeing on zero.
  EXPECT_GT(std::abs(r_ref.signals.Column("position_m").back()), 1e-3);
}

const char* kPd = "kind = \"pd_microcontroller\"";
const char* kLightMass = "mass_kg = 1e-6";
const char* kStiffOil = "bulk_modulus_pa = 1e13";

// The stiff methods, by their [solver] method names.
class StiffMethod : public testing::TestWithParam<const char*> {
 protected:
  std::string Line() const { return fmt::format("method = \"{}\"", GetParam()); }
};
INSTANTIATE_TEST_SUITE_P(Implicit, StiffMethod, testing::Values("bdf", "rosenbrock"));

TEST_P(StiffMethod, LightMassCornerAgreesWithDopri5) {
  ExpectAgree(Build(kLightMass, kPd, 0.4, Line()),
              Build(kLightMass, kPd, 0.4, "method = \"dopri5\""), kPositionBoundM);
}

TEST_P(StiffMethod, StiffOilCornerAgreesWithDopri5) {
  ExpectAgree(Build(kStiffOil, kPd, 0.4, Line()), Build(kStiffOil, kPd, 0.4, "method = \"dopri5\""),
              kPositionBoundM);
}

TEST_P(StiffMethod, LightMassCornerAgreesWithFixedStepRk4) {
  // rk4 at h = 2e-7 s: h w_h = 0.37 for w_h = 1.84e6 rad/s, inside its stability bound 2.8, and
  // (h w_h)^4 ~ 2e-2 of the hydraulic mode's own tiny amplitude; the slow motion (the valve's
  // 102 rad/s) sees (2e-5)^4. An independent method with no error control and no events located
  // on an interpolant (rk4 ends a step at every sample).
  ExpectAgree(Build(kLightMass, kPd, 0.05, Line()),
              Build(kLightMass, kPd, 0.05, "method = \"rk4\"\nfixed_step_s = 2e-7"),
              kPositionBoundM);
}

TEST_P(StiffMethod, StiffOilCornerAgreesWithFixedStepRk4) {
  // rk4 at h = 2e-8 s: h w_h = 0.05 on the hydraulic mode (2.7e6 rad/s).
  ExpectAgree(Build(kStiffOil, kPd, 0.03, Line()),
              Build(kStiffOil, kPd, 0.03, "method = \"rk4\"\nfixed_step_s = 2e-8"),
              kPositionBoundM);
}

TEST_P(StiffMethod, OutputsBetweenSamplesAgreeWithDopri5) {
  // Ten outputs per sample, the samples off the output grid: every row, not only the sample
  // instants, holds the stiff states right. rosenbrock's Hermite interpolant put the load
  // pressure 12-18 kPa off between samples here before its steps landed on the outputs.
  const std::string plant = std::string(kStiffOil);
  const std::string pd = std::string(kPd) + "\nsample_period_s = 7e-4";
  const SimulationResult tested = Simulate(Build(plant, pd, 0.05, Line(), 1e-4));
  const SimulationResult reference = Simulate(Build(plant, pd, 0.05, "method = \"dopri5\"", 1e-4));
  ASSERT_EQ(ToString(tested.counters.method), GetParam());
  double at_s = 0.0;
  EXPECT_LT(MaxGap(tested.signals, reference.signals, "load_pressure_pa", &at_s), 100.0) << at_s;
  EXPECT_LT(MaxGap(tested.signals, reference.signals, "velocity_m_s", &at_s), 1e-5) << at_s;
  EXPECT_LT(MaxGap(tested.signals, reference.signals, "position_m", &at_s), kPositionBoundM)
      << at_s;
}

TEST_P(StiffMethod, DefaultScenarioAgreesWithDopri5) {
  ExpectAgree(Build("", kPd, 1.0, Line()), Build("", kPd, 1.0, "method = \"dopri5\""),
              kPositionBoundM);
}

SolverMethod Method(const char* name) {
  return std::string(name) == "bdf" ? SolverMethod::kBdf : SolverMethod::kRosenbrock;
}

TEST_P(StiffMethod, TwoChamberPressAgreesWithDopri5) {
  // The single-rod press: six states, the approach, the contact with the workpiece and the
  // pressing in force control.
  Scenario tested = LoadScenario(std::string(HYDROSERVO_EXAMPLES_DIR) + "/press_single_rod.toml");
  tested.duration_s = 2.2;
  Scenario reference = tested;
  tested.solver.method = Method(GetParam());
  reference.solver.method = SolverMethod::kDopri5;
  const SimulationResult pressed = Simulate(tested);
  const auto& force = pressed.signals.Column("external_force_n");
  EXPECT_GT(*std::max_element(force.begin(), force.end()), 1000.0);  // it pressed
  ExpectAgree(tested, reference, kPositionBoundM);
}

TEST_P(StiffMethod, ForceTableAgreesWithDopri5) {
  // A two-chamber plant driven by a force table: its right-hand side depends on time itself,
  // which rosenbrock takes through df/dt. Without it the step's order in time falls to 1 and
  // the error control pays in steps: 10,441 on the press against 1,721 with a constant force.
  const auto build = [](const char* force, const std::string& solver) {
    return ParseScenario(fmt::format("[plant]\nkind = \"two_chamber\"\nmass_kg = 1e-3\n"
                                     "[external_force]\n{}\n[simulation]\nduration_s = 0.4\n"
                                     "[solver]\n{}\n",
                                     force, solver),
                         "table.toml");
  };
  const char* table = "kind = \"table\"\ntimes_s = [0.0, 0.2, 0.4]\nforces_n = [0.0, 2000.0, 0.0]";
  const char* constant = "kind = \"constant\"\nforce_n = 1000.0";
  const std::string line = fmt::format("method = \"{}\"", GetParam());
  ExpectAgree(build(table, line), build(table, "method = \"dopri5\""), kPositionBoundM);
  const long table_steps = Simulate(build(table, line), {.record_signals = false}).counters.steps;
  const long constant_steps =
      Simulate(build(constant, line), {.record_signals = false}).counters.steps;
  EXPECT_LT(table_steps, 2 * constant_steps);
}

TEST_P(StiffMethod, ContinuousControllerOnTheLightMassCorner) {
  // A continuous PD: the command is a function of the state inside the step, whose Jacobian
  // then carries B dk/dx.
  const char* pd = "kind = \"pd_continuous\"";
  ExpectAgree(Build(kLightMass, pd, 0.4, Line()), Build(kLightMass, pd, 0.4, "method = \"dopri5\""),
              kPositionBoundM);
}

TEST_P(StiffMethod, ContinuousPidOnASineAgreesWithDopri5) {
  // A controller state (the PID's integral, integrated with the plant's) and a reference that
  // moves with time inside every step (rosenbrock takes it through df/dt), on a light piston
  // whose lightly damped mode BDF's orders 3-5 are not stable for.
  const std::string pid =
      "kind = \"pid_continuous\"\nki_v_per_m_s = 2000\n[reference]\nkind = \"sine\"\n"
      "amplitude_m = 0.01\nfrequency_hz = 2";
  ExpectAgree(Build("mass_kg = 1e-3", pid, 0.3, Line()),
              Build("mass_kg = 1e-3", pid, 0.3, "method = \"dopri5\""), kPositionBoundM);
}

// The first instant the spool sits exactly on its stop (the reset sets it there), on a 1 us grid.
double FirstCaptureS(const Scenario& s) {
  const SimulationResult r = Simulate(s);
  const double stop_m = std::get<PlantParameters>(s.plant).max_spool_position_m;
  const auto& spool = r.signals.Column("spool_position_m");
  for (std::size_t i = 0; i < spool.size(); ++i)
    if (std::abs(spool[i]) == stop_m) return r.signals.Column("t_s")[i];
  ADD_FAILURE() << "the spool never reached its stop";
  return -1.0;
}

TEST_P(StiffMethod, SpoolStopFiresWhenDopri5Says) {
  // The default loop's 39 mm step saturates the valve within milliseconds; the witness is located
  // by CVODE's root finding, or on rosenbrock's Hermite interpolant, and on dopri5's dense output.
  for (const char* plant : {"", kStiffOil}) {
    SCOPED_TRACE(plant);
    const double tested_s = FirstCaptureS(Build(plant, kPd, 0.1, Line(), 1e-6));
    const double dopri5_s = FirstCaptureS(Build(plant, kPd, 0.1, "method = \"dopri5\"", 1e-6));
    EXPECT_GT(dopri5_s, 0.0);
    EXPECT_NEAR(tested_s, dopri5_s, 1.5e-6);  // the same grid instant, or the next
  }
}

TEST_P(StiffMethod, OpenLoopSineCapturesAndReleasesTheSpoolAsDopri5Does) {
  // 12 V peaks drive the spool onto both stops and a command falling below 10 V pulls it off:
  // a command that moves inside every step, and a witness that depends on it.
  const auto sine = [](const char* method) {
    return ParseScenario(fmt::format("[controller]\nkind = \"open_loop\"\n[command]\nkind = "
                                     "\"sine\"\namplitude_v = 12.0\nfrequency_hz = 2.0\n"
                                     "[simulation]\nduration_s = 1.0\n[solver]\nmethod = \"{}\"\n",
                                     method),
                         "sine.toml");
  };
  const SimulationResult a = Simulate(sine(GetParam()));
  const SimulationResult b = Simulate(sine("dopri5"));
  EXPECT_EQ(a.counters.spool_stop_events, b.counters.spool_stop_events);
  EXPECT_GT(b.counters.spool_stop_events, 0);
  double at_s = 0.0;
  EXPECT_LT(MaxGap(a.signals, b.signals, "position_m", &at_s), kPositionBoundM) << at_s;
}

TEST(Rosenbrock, FollowsAPistonLeavingItsEndStop) {
  // A light piston pressed onto its +0.1 m stop by a slow sine, released near t = 0.516 s: the
  // step across the release (a kink of the contact force) was cut to a sliver, else the next
  // output's velocity was 9.4e-5 m/s off (90 % of it), its pressure 17 Pa.
  const auto run = [](const char* method) {
    return Simulate(ParseScenario(
        fmt::format("[plant]\nmass_kg = 1e-3\n[initial]\nposition_m = 0.096\n[controller]\n"
                    "kind = \"open_loop\"\n[command]\nkind = \"sine\"\namplitude_v = 2.0\n"
                    "frequency_hz = 1.0\n[simulation]\nduration_s = 0.6\n[solver]\nmethod = "
                    "\"{}\"\n",
                    method),
        "release.toml"));
  };
  const SimulationResult tested = run("rosenbrock");
  const SimulationResult reference = run("dopri5");
  double at_s = 0.0;
  EXPECT_LT(MaxGap(tested.signals, reference.signals, "velocity_m_s", &at_s), 2e-5) << at_s;
  EXPECT_LT(MaxGap(tested.signals, reference.signals, "load_pressure_pa", &at_s), 5.0) << at_s;
  // It did reach the stop and leave it.
  const auto& x = reference.signals.Column("position_m");
  EXPECT_GT(*std::max_element(x.begin(), x.end()), 0.1);
  EXPECT_LT(x.back(), 0.1);
}

TEST(Bdf, NamesAStiffModeOutsideItsStabilitySector) {
  // mass 0.00919 kg: the hydraulic mode at 1.92e4 rad/s rings in motion (damping ratio 0.012);
  // bdf's velocity is 6.3e-5 m/s and its load pressure 40 Pa off dopri5 there, rosenbrock's
  // 6e-6 m/s and 3.7 Pa. At rest friction's slope at v = 0 damps it: only the moving probe sees it.
  const SolverChoice light =
      Simulate(Build("mass_kg = 0.00919", kPd, 0.01, "method = \"bdf\"")).solver;
  EXPECT_NEAR(light.lightly_damped_mode_rad_s, 1.92e4, 0.01e4);
  EXPECT_LT(light.lightly_damped_mode_damping, 0.05);
  EXPECT_NE(Explain(light).find("outside the stability sector of BDF's orders 3 to 5"),
            std::string::npos);
  // A continuous PD with outputs every 1e-4 s: CVODE's steps are its own, the note stays.
  EXPECT_NEAR(Simulate(Build("mass_kg = 0.00919", "kind = \"pd_continuous\"", 0.01,
                             "method = \"bdf\"", 1e-4))
                  .solver.lightly_damped_mode_rad_s,
              1.92e4, 0.01e4);
  // The note is earned: bdf is off there by far more than its tolerance (1e-7 m/s), rosenbrock
  // not.
  const auto run = [](const char* method) {
    return Simulate(Build("mass_kg = 0.00919", kPd, 0.2, fmt::format("method = \"{}\"", method)));
  };
  const SimulationResult reference = run("dopri5");
  double at_s = 0.0;
  const double bdf_gap = MaxGap(run("bdf").signals, reference.signals, "velocity_m_s", &at_s);
  EXPECT_GT(bdf_gap, 1e-5) << at_s;
  EXPECT_LT(MaxGap(run("rosenbrock").signals, reference.signals, "velocity_m_s", &at_s),
            bdf_gap / 3.0)
      << at_s;
  // The bulk-modulus corner's modes are well damped (bdf is 5e-8 m off rk4 there). The default's
  // hydraulic mode, damping ratio 0.5, leaves BDF5's sector alone (bdf's position is 4.3e-8 m off
  // dopri5 there, rosenbrock's 4.5e-10 m). The note is bdf's alone.
  const SolverChoice oil = Simulate(Build(kStiffOil, kPd, 0.01, "method = \"bdf\"")).solver;
  EXPECT_EQ(oil.lightly_damped_mode_rad_s, 0.0);
  Scenario default_bdf = DefaultScenario();
  default_bdf.solver.method = SolverMethod::kBdf;
  const SolverChoice def = Simulate(default_bdf).solver;
  EXPECT_NEAR(def.lightly_damped_mode_rad_s, 621.0, 1.0);
  EXPECT_NE(Explain(def).find("outside the stability sector of BDF5,"), std::string::npos);
  const SolverChoice ros =
      Simulate(Build("mass_kg = 0.00919", kPd, 0.01, "method = \"rosenbrock\"")).solver;
  EXPECT_EQ(Explain(ros).find("stability sector"), std::string::npos);
}

TEST(Auto, ChoosesRosenbrockOnTheCornersAndDopri5OnTheDefault) {
  EXPECT_EQ(Simulate(Build(kLightMass, kPd, 0.01, "")).counters.method, SolverMethod::kRosenbrock);
  EXPECT_EQ(Simulate(Build(kStiffOil, kPd, 0.01, "")).counters.method, SolverMethod::kRosenbrock);
  EXPECT_EQ(Simulate(Build(kLightMass, "kind = \"pd_continuous\"", 0.01, "")).counters.method,
            SolverMethod::kRosenbrock);
  const SimulationResult def = Simulate(DefaultScenario());
  EXPECT_EQ(def.solver.requested, SolverMethod::kAuto);
  EXPECT_EQ(def.counters.method, SolverMethod::kDopri5);
  EXPECT_LT(def.solver.stiffness_index, kStiffnessLimit);
}

TEST(Auto, DefaultScenarioIsBitIdenticalToDopri5) {
  Scenario explicit_dopri5 = DefaultScenario();
  explicit_dopri5.solver.method = SolverMethod::kDopri5;
  const SimulationResult a = Simulate(DefaultScenario());
  const SimulationResult b = Simulate(explicit_dopri5);
  ASSERT_EQ(a.signals.size(), b.signals.size());
  for (const std::string& name : a.signals.names())
    for (std::size_t i = 0; i < a.signals.size(); ++i)
      ASSERT_EQ(a.signals.Column(name)[i], b.signals.Column(name)[i]) << name << " row " << i;
  EXPECT_EQ(a.counters.steps, b.counters.steps);
}

TEST(Auto, EveryShippedExampleRunsDopri5) {
  for (const char* name : {"paper_mcu", "paper_continuous", "paper_open_loop_sine", "press_stroke",
                           "press_single_rod"}) {
    Scenario s = LoadScenario(std::string(HYDROSERVO_EXAMPLES_DIR) + "/" + name + ".toml");
    s.solver.method = SolverMethod::kAuto;
    s.duration_s = std::min(s.duration_s, 0.01);
    s.output_step_s = std::min(s.output_step_s, s.duration_s);
    EXPECT_EQ(Simulate(s, {.record_signals = false}).counters.method, SolverMethod::kDopri5)
        << name;
  }
}

}  // namespace
}  // namespace hydroservo
