// compare and tune on the single-rod press (examples/press_single_rod.toml): the position loops
// in free air with each direction's own gain, the press cycle's force PI against its workpiece.

#include <cmath>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "io/scenario_file.h"
#include "io/scenario_toml.h"
#include "linear/frequency_response.h"
#include "linear/pole_placement.h"
#include "model/steady_motion.h"
#include "sensors/pressure_transducer.h"
#include "simulation/components.h"
#include "simulation/force_metrics.h"
#include "study/compare.h"
#include "study/loop_models.h"
#include "study/tuning.h"

namespace hydroservo {
namespace {

Scenario Press() {
  return LoadScenario(std::string(HYDROSERVO_EXAMPLES_DIR) + "/press_single_rod.toml");
}

double MeanOver(const SignalLog& log, const char* column, double from_s, double to_s,
                const char* minus = nullptr) {
  const auto t = log.Column("t_s"), a = log.Column(column);
  double sum = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] >= from_s && t[i] <= to_s) sum += a[i] - (minus ? log.Column(minus)[i] : 0.0), ++n;
  return sum / n;
}

TEST(TwoChamberCompare, ThePdsFollowingErrorOnEachRampIsThatOfTheSteadyMotion) {
  // On a ramp at speed v the sampled PD holds u = Kp e - Kd v, and the plant at that steady motion
  // needs the command u* that FindSteadyMotion solves for (an independent method: Newton on the
  // plant's equations, no simulation): e = (u* + Kd v) / Kp. Extending and retracting differ.
  const Scenario press = Press();
  const ComparisonRow row = CompareControllers(press, {"pd"}).at(0);
  const Scenario free = PositionLoopBase(press);
  const std::unique_ptr<Plant> plant = MakePlant(free);
  const std::vector<StateInfo> states(plant->states().begin(), plant->states().end());
  const PressStrokeShape shape;
  const MicrocontrollerPdOptions pd;  // the paper's gains, compare's "pd"
  // The segments' middles: the approach (0.1 m/s out), the press (0.03 m/s out), the return.
  const double approach_end_s = shape.rest_s + shape.approach_distance / shape.approach_speed_per_s;
  const double press_end_s = approach_end_s + shape.press_distance / shape.press_speed_per_s;
  const double return_start_s = press_end_s + shape.dwell_s;
  struct Segment {
    double from_s, to_s, velocity_m_s;
  };
  const double back_s = (shape.approach_distance + shape.press_distance) / shape.return_speed_per_s;
  const Segment segments[] = {
      {approach_end_s - 0.2, approach_end_s - 0.05, shape.approach_speed_per_s},
      {press_end_s - 1.5, press_end_s - 0.2, shape.press_speed_per_s},
      {return_start_s + 0.3, return_start_s + back_s - 0.1, -shape.return_speed_per_s}};
  double errors[3];
  for (int k = 0; k < 3; ++k) {
    const Segment& s = segments[k];
    const double x_mid = MeanOver(row.press_signals, "reference_m", s.from_s, s.to_s);
    const SteadyMotion m =
        FindSteadyMotion(*plant, InitialState(free, states), x_mid, s.velocity_m_s);
    const double predicted_m = (m.command_v + pd.kd_v_s_per_m * s.velocity_m_s) / pd.kp_v_per_m;
    errors[k] = MeanOver(row.press_signals, "reference_m", s.from_s, s.to_s, "position_m");
    // 1.5 % : the 10-bit PWM's 9.8 mV steps and the 12-bit ADC's 0.049 mm average out over the
    // segment; the rest is the filtered difference's lag on a ramp (none) and the position drift.
    EXPECT_NEAR(errors[k], predicted_m, 0.015 * std::abs(predicted_m) + 2e-5)
        << "segment " << k << " at " << s.velocity_m_s << " m/s";
  }
  // The single-rod cylinder retracts with its smaller area and the edges PB, AT: per unit speed
  // its error is not the extending one's.
  EXPECT_GT(std::abs(std::abs(errors[2]) / 0.1 - errors[0] / 0.1), 0.05 * errors[0] / 0.1);
}

TEST(TwoChamberCompare, RunsTheControllersThePlantSupportsAndRefusesTheOthersByName) {
  const Scenario press = Press();
  EXPECT_EQ(DefaultComparedControllers(press), (std::vector<std::string>{"pd", "pid", "smc"}));
  for (const ComparisonRow& r : CompareControllers(press, DefaultComparedControllers(press))) {
    const double start_m = press.initial_state.Find("position_m").value();
    // Two counts of the 12-bit potentiometer, plus the PD's friction offset F_c / (Kp K_F).
    EXPECT_NEAR(r.step.final_position_m, start_m + 0.039, 3e-4) << r.controller;
    EXPECT_LT(*r.press.max_tracking_error_m, 0.012) << r.controller;
  }
  for (const char* name : {"statefb", "fl"}) {
    try {
      ControllerFor(name, press);
      ADD_FAILURE() << name << " ran on the two-chamber plant";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("allowed on this plant: pd, pid, smc"),
                std::string::npos)
          << e.what();
    }
  }
  // The PID's feedforward is the midpoint of the two directions' 1 / K_v.
  const DirectionalVelocityGains k = TwoChamberVelocityGains(press);
  EXPECT_GT(k.extend_m_s_per_v, k.retract_m_s_per_v);
  const auto pid = std::get<MicrocontrollerLawOptions>(ControllerFor("pid", press));
  EXPECT_DOUBLE_EQ(pid.law.velocity_feedforward_v_s_per_m,
                   0.5 / k.extend_m_s_per_v + 0.5 / k.retract_m_s_per_v);
}

TEST(TwoChamberTune, ThePressCyclesApproachIsThePidMicrocontrollerItIsTunedAs) {
  // The position runs replace the cycle by a pid_microcontroller with its gains and timing; until
  // contact the two are one law, sample for sample.
  Scenario cycle = Press();
  const auto& c = std::get<PressCycleOptions>(cycle.controller);
  Scenario pid = cycle;
  MicrocontrollerLawOptions law;
  law.law.kp_v_per_m = c.kp_v_per_m;
  law.law.ki_v_per_m_s = c.ki_v_per_m_s;
  law.law.kd_v_s_per_m = c.kd_v_s_per_m;
  law.law.velocity_feedforward_v_s_per_m = 0.0;
  law.sample_period_s = c.sample_period_s;
  law.delay_samples = c.delay_samples;
  law.dac_bits = c.dac_bits;
  law.derivative_filter_time_constant_s = c.derivative_filter_time_constant_s;
  pid.controller = law;
  const SignalLog a = Simulate(cycle).signals, b = Simulate(pid).signals;
  const auto f = a.Column("piston_force_n");
  std::size_t compared = 0;
  for (std::size_t i = 0; i < a.size() && f[i] < 0.5 * c.contact_force_n; ++i, ++compared)
    ASSERT_EQ(a.Column("position_m")[i], b.Column("position_m")[i]) << a.Column("t_s")[i];
  EXPECT_GT(compared, 1000u);
}

TEST(TwoChamberTune, PositionLoopOfThePressCycleMeetsItsFloorsOnBothDirections) {
  TuningOptions o;
  o.max_evaluations = 20;
  const TuningResult r = Tune(Press(), o);
  EXPECT_EQ(r.kind, "press_cycle");
  EXPECT_EQ(r.controller, TunedLaw::kPd);  // the file's Ki is 0
  // Seven positions (the step's two ends, five across the travel of the step and the press
  // stroke), extending and retracting at each.
  ASSERT_EQ(r.models.size(), 14u);
  EXPECT_TRUE(r.feasible) << r.infeasibility;
  for (const ModelMargins& m : r.models) {
    EXPECT_GE(m.phase_margin_deg, o.min_phase_margin_deg - 1e-3) << m.label;
    EXPECT_GE(m.gain_margin_db, o.min_gain_margin_db - 1e-3) << m.label;
  }
  EXPECT_LE(r.objective, r.initial_objective);
  // The written cycle is the file's with the new position gains.
  const auto& tuned = std::get<PressCycleOptions>(r.tuned.controller);
  EXPECT_EQ(tuned.kp_v_per_m, r.kp_v_per_m);
  EXPECT_EQ(tuned.force_kp_v_per_n,
            std::get<PressCycleOptions>(Press().controller).force_kp_v_per_n);
  EXPECT_EQ(ScenarioToToml(ParseScenario(ScenarioToToml(r.tuned), "t.toml")),
            ScenarioToToml(r.tuned));
}

TEST(TwoChamberTune, ForceModelHasTheDesignNotesGainAndTheFileGainsItsMargins) {
  // press_cycle_controller.h works the force loop by hand: F / u = K_F / s with K_F ~ 6.1e4
  // N/(V s) near 5 kN, and the file's PI (5e-4 V/N, 5e-3 V/(N s)) crossing over at 32 rad/s with
  // 44 deg and 10.7 dB. The linearization of the whole plant at the press point must agree.
  const Scenario press = Press();
  const std::vector<LoopModel> models = ForceLoopModels(press);
  ASSERT_EQ(models.size(), 2u);
  const double w = 10.0;  // between the leakage's corner and the valve
  const double delay_s = 1.5e-3;
  const TransferFunction pade(Polynomial({-delay_s / 2, 1.0}), Polynomial({delay_s / 2, 1.0}));
  double pm = 1e9, gm = 1e9;
  for (const LoopModel& model : models) {
    const double k_f = std::abs(model.plant.FrequencyResponse(w)) * w;
    const Margins m =
        ComputeMargins(Series(LoopTransfer({5e-4, 5e-3, 0.0, 0.0}, model.plant), pade));
    std::printf("%s: K_F %.4g N/(V s), crossover %.4g rad/s, PM %.4g deg, GM %.4g dB\n",
                model.label.c_str(), k_f, m.gain_crossover_rad_s(), m.phase_margin_deg(),
                m.gain_margin_db());
    // The hand design's flows are the pressing edges' (Q_PA, Q_BT): pressing on's model.
    if (&model == &models[0]) {
      EXPECT_NEAR(k_f, 6.1e4, 0.05 * 6.1e4) << model.label;
      EXPECT_NEAR(m.gain_crossover_rad_s(), 32.0, 0.05 * 32.0) << model.label;
    }
    EXPECT_GT(m.gain_crossover_rad_s(), 25.0) << model.label;
    EXPECT_LT(m.gain_crossover_rad_s(), 42.0) << model.label;
    pm = std::min(pm, m.phase_margin_deg());
    gm = std::min(gm, m.gain_margin_db());
  }
  // The hand design's margins (44 deg, 10.7 dB, of an integrator model without friction) are
  // those of the worse direction, easing off; the model without the friction's smoothing (no
  // damping: it added 2.7 deg and 1.8 dB) gives 41.3 deg and 8.9 dB.
  EXPECT_NEAR(pm, 44.0, 3.5);
  EXPECT_NEAR(gm, 10.7, 2.5);
}

TEST(TwoChamberTune, ATunedForceLoopPressesAtItsSetpointWithinTheTransducersAccuracy) {
  TuningOptions o;
  o.loop = TuningLoop::kForce;
  o.max_evaluations = 40;  // the file's gains sit at 44.99 deg easing off: the search needs ~34
  const Scenario press = Press();
  const TuningResult r = Tune(press, o);
  EXPECT_TRUE(r.feasible) << r.infeasibility;
  EXPECT_EQ(r.kind, "press_cycle");
  EXPECT_LE(r.objective, r.initial_objective);
  for (const ModelMargins& m : r.models)
    EXPECT_GE(m.phase_margin_deg, o.min_phase_margin_deg - 1e-3) << m.label;
  const auto& cycle = std::get<PressCycleOptions>(r.tuned.controller);
  EXPECT_EQ(cycle.force_kp_v_per_n, r.gains[0].tuned);
  // The steady pressing force: over the dwell's second half, within (A1 + A2) / 2 of one
  // transducer step of the setpoint (the force PI's integral drives the estimate's mean there).
  const SignalLog log = Simulate(r.tuned).signals;
  const auto f = ComputeForceMetrics(log, PressDwell(r.tuned));
  ASSERT_TRUE(f && f->dwell);
  const auto& plant = std::get<TwoChamberOptions>(press.plant).parameters;
  const PressureTransducer transducer(press.pressure_sensors, plant.supply_pressure_pa);
  const double bound_n =
      (plant.cap_area_m2 + plant.rod_side_area_m2) * transducer.resolution_pa() / 2.0;
  const double mean_n = MeanOver(log, "piston_force_n", f->dwell->start_s + cycle.dwell_s / 2,
                                 f->dwell->start_s + cycle.dwell_s);
  EXPECT_NEAR(mean_n, cycle.press_force_n, bound_n);
  // The force loop is the press cycle's alone; the paper's loop has none.
  o.max_evaluations = 10;
  EXPECT_THROW(Tune(DefaultScenario(), o), std::invalid_argument);
}

}  // namespace
}  // namespace hydroservo
