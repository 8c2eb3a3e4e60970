#include "study/tuning.h"

#include <cmath>
#include <complex>
#include <string>

#include <fmt/format.h>

#include <gtest/gtest.h>

#include "io/scenario_file.h"
#include "io/scenario_toml.h"
#include "report/tuning_text.h"
#include "simulation/metrics.h"

namespace hydroservo {
namespace {

TEST(Tuning, LowersTheItaeAndKeepsTheMargins) {
  for (const char* controller : {"pd", "pid"}) {
    TuningOptions o;
    o.controller = controller;
    o.min_gain_margin_db = 8.0;
    o.min_phase_margin_deg = 50.0;
    const TuningResult r = Tune(DefaultScenario(), o);
    EXPECT_TRUE(r.feasible) << controller << ": " << r.infeasibility;
    EXPECT_LT(r.objective, 0.8 * r.initial_objective) << controller;
    EXPECT_GE(r.gain_margin_db, 8.0 - 0.05) << controller;
    EXPECT_GE(r.phase_margin_deg, 50.0 - 0.5) << controller;
    // COBYLA's own end: its step fell below xtol_rel within the 150 evaluations.
    EXPECT_EQ(r.search_status, SearchStatus::kConvergedStep) << ToString(r.search_status);
    EXPECT_LT(r.evaluations, o.max_evaluations) << controller;
    // Deterministic: the same search gives the same gains.
    const TuningResult again = Tune(DefaultScenario(), o);
    EXPECT_EQ(again.kp_v_per_m, r.kp_v_per_m);
  }
  TuningOptions bad;
  bad.controller = "lqr";
  EXPECT_THROW(Tune(DefaultScenario(), bad), std::invalid_argument);
  EXPECT_EQ(ParseTuningLoop("force"), TuningLoop::kForce);
  EXPECT_EQ(ToString(ParseTuningLoop("position")), "position");
  try {
    ParseTuningLoop("speed");
    ADD_FAILURE() << "--loop speed was taken";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "--loop speed: allowed: position, force");
  }
}

TEST(Tuning, TheEvaluationLimitIsTheSearchsStatus) {
  TuningOptions o;
  o.controller = "pd";
  o.max_evaluations = 10;  // the start and a first simplex: COBYLA cannot have converged
  const TuningResult r = Tune(DefaultScenario(), o);
  EXPECT_EQ(r.search_status, SearchStatus::kEvaluationLimit) << ToString(r.search_status);
  EXPECT_EQ(r.evaluations, 10);
  EXPECT_EQ(r.loop, TuningLoop::kPosition);
  EXPECT_EQ(ToString(r.search_status), "evaluation_limit");
}

TEST(Tuning, AFloorNoGainsCanMeetIsReportedAsInfeasible) {
  // Issue 10: with a 60 dB floor the search ended at 51.6 dB and said it converged, with "phase
  // inf deg". Each gain may fall to 1/20 of the start (Kp 1000 V/m, Kd 7.4 V s/m); even there
  // the gain margin stays below 60 dB, so no feasible point exists.
  const Scenario base = DefaultScenario();
  const LoopCheck lowest = CheckLoop(base, 1000.0 * std::exp(-3.0), 0.0, 7.4 * std::exp(-3.0));
  ASSERT_LT(lowest.margins.gain_margin_db(), 60.0);
  TuningOptions o;
  o.controller = "pd";
  o.min_gain_margin_db = 60.0;
  const TuningResult r = Tune(base, o);
  EXPECT_FALSE(r.feasible);
  EXPECT_LT(r.gain_margin_db, 60.0);
  EXPECT_NE(r.infeasibility.find("gain margin"), std::string::npos) << r.infeasibility;
  EXPECT_NE(r.infeasibility.find("below the floor 60 dB"), std::string::npos) << r.infeasibility;
  EXPECT_EQ(r.infeasibility.find("phase margin"), std::string::npos) << r.infeasibility;
  EXPECT_EQ(SearchSummary(r).find("converged"), std::string::npos) << SearchSummary(r);
  // The search's own end is kept beside the verdict: infeasible whichever way COBYLA stopped.
  if (r.search_status == SearchStatus::kEvaluationLimit) {
    EXPECT_EQ(r.evaluations, o.max_evaluations);
  }
  // The phase margin is a true one, checked against its definition on the loop itself: |L| = 1
  // at the crossover and PM = 180 deg + arg L there (the old grid missed this low crossover).
  // CheckLoop's loop is the at-rest model's, the first of the result's.
  const ModelMargins& rest = r.models.at(0);
  ASSERT_EQ(rest.label, "at rest");
  ASSERT_TRUE(std::isfinite(rest.phase_margin_deg));
  const TransferFunction l = CheckLoop(base, r.kp_v_per_m, r.ki_v_per_m_s, r.kd_v_s_per_m).loop;
  const Complex at = l.FrequencyResponse(rest.gain_crossover_rad_s);
  // The sampled loop in z: its coefficients carry the discretization's rounding.
  EXPECT_NEAR(std::abs(at), 1.0, 1e-10);
  EXPECT_NEAR(rest.phase_margin_deg, 180.0 + std::arg(at) * 180 / M_PI, 1e-9);
  EXPECT_LE(r.phase_margin_deg, rest.phase_margin_deg);  // the result's is the worst model's
}

// Issue 11: `--controller pd` tuned the PID with Ki = 0 plus a velocity feedforward no pd kind
// accepts, and printed Kp and Kd alone, so copying them gave another loop. The tuned scenario, as
// written to a file and read back, must give the objective the search reported: the ITAE of the
// step and of the press stroke, each over the starting design's, recomputed here from the file's
// runs and the start the reader builds from the kind alone (the paper's PD, the designed PID).
double Itae(const Scenario& s) {
  const SignalLog log = Simulate(s).signals;
  const auto t = log.Column("t_s"), r = log.Column("reference_m"), y = log.Column("position_m");
  double sum = 0.0;
  for (std::size_t i = 1; i < t.size(); ++i)
    sum += t[i] * std::abs(r[i] - y[i]) * (t[i] - t[i - 1]);
  return sum;
}

Scenario PressStroke(Scenario s) {
  s.reference = Reference::PressStroke({});
  s.initial_state = {};
  s.initial_state.Set("position_m", PressStrokeShape{}.start);
  s.duration_s = s.reference.breakpoints_s().back() + 0.5;
  return s;
}

TEST(Tuning, TheWrittenScenarioReproducesTheTunedObjective) {
  for (const char* controller : {"pd", "pid"}) {
    TuningOptions o;
    o.controller = controller;
    o.max_evaluations = 20;
    const TuningResult r = Tune(DefaultScenario(), o);
    const Scenario file = ParseScenario(ScenarioToToml(r.tuned), "tuned.toml");
    const Scenario start = ParseScenario(
        fmt::format("[controller]\nkind = \"{}_microcontroller\"\n", controller), "start.toml");
    const double objective =
        Itae(file) / Itae(start) + Itae(PressStroke(file)) / Itae(PressStroke(start));
    EXPECT_NEAR(objective, r.objective, 1e-12) << controller;
    EXPECT_LT(r.objective, r.initial_objective) << controller;
    if (std::string(controller) == "pd") {
      // The kind pd_microcontroller, whose keys are Kp and Kd: no integral, no feedforward.
      const auto& pd = std::get<MicrocontrollerPdOptions>(file.controller);
      EXPECT_EQ(pd.kp_v_per_m, r.kp_v_per_m);
      EXPECT_EQ(pd.kd_v_s_per_m, r.kd_v_s_per_m);
      EXPECT_EQ(r.velocity_feedforward_v_s_per_m, 0.0);
    } else {
      const LawOptions& law = std::get<MicrocontrollerLawOptions>(file.controller).law;
      EXPECT_EQ(law.ki_v_per_m_s, r.ki_v_per_m_s);
      // The feedforward the search kept is the design's 1 / K_v, and the file says so.
      EXPECT_EQ(law.velocity_feedforward_v_s_per_m, r.velocity_feedforward_v_s_per_m);
      EXPECT_GT(r.velocity_feedforward_v_s_per_m, 0.0);
    }
  }
}

}  // namespace
}  // namespace hydroservo

namespace hydroservo {
namespace {

// Issue 11: tune started from the paper's gains whatever the file said, and --controller
// defaulted to pid, so a PD scenario came back a PID.
TEST(Tuning, StartsFromTheFilesGainsInTheFilesFamily) {
  const Scenario pd = ParseScenario(
      "[controller]\nkind = \"pd_microcontroller\"\nkp_v_per_m = 600\nkd_v_s_per_m = 5\n",
      "pd.toml");
  TuningOptions o;  // no --controller: the file's family
  o.max_evaluations = 10;
  const TuningResult r = Tune(pd, o);
  EXPECT_EQ(r.controller, TunedLaw::kPd);
  EXPECT_EQ(r.kind, "pd_microcontroller");
  EXPECT_EQ(r.initial_kp, 600.0);
  EXPECT_EQ(r.initial_kd, 5.0);
  EXPECT_TRUE(std::holds_alternative<MicrocontrollerPdOptions>(r.tuned.controller));

  const Scenario pid = ParseScenario(
      "[controller]\nkind = \"pid_microcontroller\"\nkp_v_per_m = 800\nki_v_per_m_s = 900\n"
      "kd_v_s_per_m = 6\nvelocity_feedforward_v_s_per_m = 50\nanti_windup = \"back_calculation\"\n",
      "pid.toml");
  const TuningResult q = Tune(pid, o);
  EXPECT_EQ(q.controller, TunedLaw::kPid);
  EXPECT_EQ(q.initial_kp, 800.0);
  EXPECT_EQ(q.initial_ki, 900.0);
  EXPECT_EQ(q.initial_kd, 6.0);
  // Everything else of [controller] is the file's: the feedforward and the anti-windup.
  const auto& law = std::get<MicrocontrollerLawOptions>(q.tuned.controller).law;
  EXPECT_EQ(law.velocity_feedforward_v_s_per_m, 50.0);
  EXPECT_EQ(law.anti_windup, AntiWindup::kBackCalculation);

  // A kind with no PD or PID gains needs --controller, and says so.
  const Scenario sf =
      ParseScenario("[controller]\nkind = \"state_feedback_microcontroller\"\n", "sf.toml");
  try {
    Tune(sf, o);
    ADD_FAILURE() << "a state feedback was tuned without --controller";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("give --controller pd or pid"), std::string::npos)
        << e.what();
  }
}

// Issue 11: `tune --out` wrote firmware = false for a firmware = true base, without a word.
TEST(Tuning, KeepsTheFirmwareAndSearchesWithinItsFormats) {
  // Kp at most 6399.8 V/m in the firmware's kp_q8 on the paper's 10-bit ADC and PWM: a start at
  // 3000 V/m could reach 20 x 3000 without the format's bound.
  const Scenario base = ParseScenario(
      "[controller]\nkind = \"pd_microcontroller\"\nfirmware = true\nkp_v_per_m = 3000\n",
      "fw.toml");
  TuningOptions o;
  o.max_evaluations = 25;
  const TuningResult r = Tune(base, o);
  const auto& pd = std::get<MicrocontrollerPdOptions>(r.tuned.controller);
  EXPECT_TRUE(pd.firmware);
  EXPECT_LE(pd.kp_v_per_m, 6399.8);
  // The written file holds it and reads back (the reader refuses a gain the format cannot hold).
  const std::string toml = ScenarioToToml(r.tuned);
  EXPECT_NE(toml.find("firmware = true"), std::string::npos);
  EXPECT_NO_THROW(ParseScenario(toml, "tuned.toml"));
  bool said = false;
  for (const std::string& note : r.notes) said = said || note.find("firmware") != std::string::npos;
  EXPECT_TRUE(said);
}

TEST(Tuning, ReportsProgressAfterEachEvaluation) {
  TuningOptions o;
  o.max_evaluations = 10;
  int calls = 0, last = 0;
  double best = 1e300;
  o.progress = [&](const TuningProgress& p) {
    ++calls;
    EXPECT_GT(p.evaluation, last);
    EXPECT_LE(p.best_objective, best);
    EXPECT_EQ(p.max_evaluations, 10);
    last = p.evaluation, best = p.best_objective;
  };
  const TuningResult r = Tune(DefaultScenario(), o);
  EXPECT_GE(calls, 1);
  EXPECT_EQ(last, r.evaluations);
}

// Issue 25.3: margins met on every linear model do not make a loop that settles. An 8-bit ADC over
// a 1 m stroke reads the position in 3.9 mm steps; the tuned PD met 6 dB and 45 deg and "the search
// converged", while `simulate` of the written scenario ended in a 1.2 mm limit cycle, wider than
// the 39 mm step's 2 % band. The check by simulation must agree with simulate's verdict, either
// way.
TEST(Tuning, ChecksTheNonlinearLoopBySimulationAsSimulateJudgesIt) {
  const Scenario coarse = ParseScenario(
      "[plant]\nhalf_stroke_m = 0.5\n[sensor]\nadc_bits = 8\n[controller]\n"
      "kind = \"pd_microcontroller\"\n",
      "coarse.toml");
  for (bool quantized : {false, true}) {
    const TuningResult r = Tune(quantized ? coarse : DefaultScenario(), TuningOptions{});
    const SimulationResult run = Simulate(r.tuned);
    const std::string verdict = StepVerdict(
        ComputeMetrics(run.signals, r.tuned.reference, r.tuned.tracks_reference()), true);
    ASSERT_TRUE(r.simulation_check.ran);
    const std::string summary = SimulationCheckSummary(r.simulation_check);
    const std::string why = TuningInfeasibility(r);
    if (quantized) {
      EXPECT_EQ(verdict, "oscillating");
      EXPECT_FALSE(r.feasible);
      EXPECT_EQ(r.simulation_check.verdict, CheckVerdict::kTunedGainsFail);
      EXPECT_TRUE(r.simulation_check.quantization_limit_cycle);
      ASSERT_FALSE(r.simulation_check.tuned.empty());
      EXPECT_EQ(r.simulation_check.tuned.front().run, CheckFinding::Run::kStep);
      EXPECT_EQ(r.simulation_check.tuned.front().kind, CheckFinding::Kind::kOscillating);
      EXPECT_NE(why.find("by simulation, with the tuned gains the scenario's step ends "
                         "in a sustained oscillation"),
                std::string::npos)
          << why;
      EXPECT_NE(why.find("a quantization limit cycle"), std::string::npos);
      EXPECT_NE(SearchSummary(r).find("the simulation check fails"), std::string::npos);
    } else {
      EXPECT_EQ(verdict, "settled");
      EXPECT_TRUE(r.feasible) << why;
      EXPECT_EQ(r.simulation_check.verdict, CheckVerdict::kNoOscillation);
      EXPECT_NEAR(r.simulation_check.raise_factor, std::pow(10.0, 6.0 / 40.0), 1e-12);
      EXPECT_NE(summary.find("x1.41 (half the 6 dB gain-margin floor)"), std::string::npos)
          << summary;
      EXPECT_NE(summary.find("no sustained oscillation"), std::string::npos);
    }
  }
}

// The closed loop's least damped pole on the paper's plant at rest, against the closed loop's own
// second-order factor found independently (the complex pair of Feedback(L)'s poles nearest the
// imaginary axis by angle) and the loop gain's peak read on a dense grid about it. On the default
// scenario that pole lies past the gain crossover, so the loop is below 0 dB there (a window
// reaching down to the integrator's low frequencies once read +25 dB).
TEST(Tuning, ReportsTheLeastDampedClosedLoopPoleOfEachModel) {
  const TuningResult r = Tune(DefaultScenario(), TuningOptions{});
  const LoopCheck at_rest = CheckLoop(DefaultScenario(), r.kp_v_per_m, 0.0, r.kd_v_s_per_m);
  Complex least{-1.0, 0.0};  // by its angle from the negative real axis
  const auto angle = [](const Complex& p) { return std::atan2(p.imag(), -p.real()); };
  // The sampled loop's poles in z, each the s = ln(z) / T of the continuous-time pole it samples.
  ASSERT_TRUE(at_rest.loop.is_discrete());
  for (const Complex& z : Feedback(at_rest.loop).Poles()) {
    if (std::abs(z) == 0.0) continue;  // the delay line's
    const Complex pole = std::log(z) / at_rest.loop.sample_time_s();
    if (pole.imag() > 0.0 && angle(pole) > angle(least)) least = pole;
  }
  const double wn = std::abs(least), zeta = -least.real() / wn;
  ASSERT_EQ(r.models.front().label, "at rest");
  const ModelMargins& m = r.models.front();
  EXPECT_NEAR(m.least_damping_ratio, zeta, 1e-9);
  EXPECT_NEAR(m.least_damped_rad_s, wn, 1e-9 * wn);
  // Well damped: no resonance of its own, so no peak is read (a window about it once read the
  // crossover's gain, +25 dB).
  EXPECT_GT(zeta, kLightDampingRatio);
  EXPECT_TRUE(std::isnan(m.least_damped_loop_peak_db));
}

// A lightly damped pair: the loop's peak about it against a dense grid's. L = K w^2 / (s (s^2 +
// 2 z w s + w^2)) with w = 400 rad/s, z = 0.01, K = 3 1/s: stable in closed loop (K < 2 z w), its
// peak K / (2 z w) = -8.5 dB.
TEST(Tuning, ReadsALightlyDampedResonancesPeak) {
  const double w = 400.0, z = 0.01, k = 3.0;
  const TransferFunction loop(Polynomial({k * w * w}), Polynomial({1.0, 2 * z * w, w * w, 0.0}));
  const LeastDampedPole pole = LeastDampedPoleOf(loop);
  double peak_db = -1e300;
  for (const BodePoint& b :
       Bode(loop, LogSpace(0.8 * pole.natural_rad_s, 1.2 * pole.natural_rad_s, 200001)))
    peak_db = std::max(peak_db, b.magnitude_db);
  EXPECT_LT(pole.damping_ratio, kLightDampingRatio);
  EXPECT_NEAR(peak_db, 20.0 * std::log10(k / (2 * z * w)), 0.1);
  EXPECT_NEAR(pole.loop_peak_db, peak_db, 0.05);
}

// A sampled loop ringing sample to sample: L(z) = 1.4 / (z - 0.5) closes with its pole at
// z = 0.5 - 1.4 = -0.9, real but negative: s = (ln 0.9 + j pi) / T, damping
// -ln 0.9 / |ln 0.9 + j pi| = 0.0335 at |s| = |ln 0.9 + j pi| / T. A real-pole test before the
// mapping to s once skipped it and read "damping ratio 1".
TEST(Tuning, ASampledPoleOnTheNegativeAxisRingsAtNyquist) {
  const double t_s = 1e-3;
  const TransferFunction loop(Polynomial({1.4}), Polynomial({1.0, -0.5}), t_s);
  const LeastDampedPole pole = LeastDampedPoleOf(loop);
  const std::complex<double> s = std::log(std::complex<double>(-0.9, 0.0)) / t_s;
  EXPECT_NEAR(pole.damping_ratio, -s.real() / std::abs(s), 1e-9);
  EXPECT_NEAR(pole.damping_ratio, 0.0335, 1e-4);
  EXPECT_NEAR(pole.natural_rad_s, std::abs(s), 1e-6 * std::abs(s));
}

// A check run that cannot go on fails the check, said so: on the random press of seed 26180 (a
// 6 kg piston at 1.6 m/s into a closed rod chamber) a run with every gain x1.41 stopped, and that
// SimulationError escaped tune as its only message.
TEST(Tuning, ACheckRunThatStopsMakesTheResultInfeasible) {
  const Scenario press = ParseScenario(R"(
[plant]
kind = "two_chamber"
cap_area_m2 = 0.00031898600667685096
rod_side_area_m2 = 0.00011929499004658656
half_stroke_m = 0.08608147776933671
cap_dead_volume_m3 = 1.685913499183348e-05
rod_dead_volume_m3 = 6.305011188413328e-06
internal_leakage_m3_per_s_pa = 2.538484853388914e-14
supply_pressure_pa = 16658396.783516362
area_gradient_m = 0.11277128549886671
mass_kg = 6.203014461044473
valve_natural_frequency_rad_s = 223.99985353495185
coulomb_friction_n = 10.627590935224767
[sensor]
adc_bits = 14
[controller]
kind = "pd_microcontroller"
kp_v_per_m = 37.5322006643015
kd_v_s_per_m = 0.05004096870416274
sample_period_s = 0.00018631718568917183
dac_bits = 8
derivative_filter_time_constant_s = 0.0035714309066508915
[reference]
kind = "step"
final_m = 0.0239270260858195
[simulation]
duration_s = 0.2
)",
                                       "seed_26180.toml");
  TuningOptions o;
  o.max_evaluations = 30;
  const TuningResult r = Tune(press, o);
  EXPECT_FALSE(r.feasible);
  EXPECT_NE(TuningInfeasibility(r).find("stops: simulation stopped at t = "), std::string::npos)
      << TuningInfeasibility(r);
  EXPECT_NE(SearchSummary(r).find("the simulation check fails"), std::string::npos)
      << SearchSummary(r);
  // A run that stops has no oscillation: it is not called a limit cycle.
  EXPECT_FALSE(r.simulation_check.quantization_limit_cycle);
  EXPECT_EQ(TuningInfeasibility(r).find("limit cycle"), std::string::npos)
      << TuningInfeasibility(r);
}

}  // namespace
}  // namespace hydroservo
