// The property suite: what must hold for any physical press, asserted on random ones
// (random_press.h). A failure prints the seed, the press and the scenario as TOML to replay:
//   hydroservo simulate replay.toml
// CI runs kPressesInCi of them; the nightly size is one command:
//   HYDROSERVO_RANDOM_PRESSES=5000 build/release/hydroservo_tests --gtest_filter='RandomPress*'
// and one seed alone: HYDROSERVO_RANDOM_PRESS_SEED=27310 HYDROSERVO_RANDOM_PRESSES=1 ...

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "io/scenario_toml.h"
#include "simulation/components.h"
#include "simulation/metrics.h"
#include "simulation/scenario_firmware.h"
#include "simulation/simulation_error.h"
#include "simulation/simulator.h"
#include "study/test/balances.h"
#include "study/test/press_suite.h"
#include "study/test/random_loop.h"
#include "study/test/random_press.h"

namespace hydroservo {
namespace {

using random_press::KindOf;
using random_press::PressCount;
using random_press::Replay;

double HalfStroke(const Scenario& s) { return MakePlant(s)->ranges().half_stroke_m; }

// One ADC count of the position, 0 without quantization (a continuous controller).
double AdcCount(const Scenario& s) {
  if (std::holds_alternative<ContinuousPdOptions>(s.controller)) return 0.0;
  return 2.0 * HalfStroke(s) / ((1 << s.sensor.adc_bits) - 1);
}

// Every signal finite, and the pressures within what the physics allows: the two-chamber plant's
// above its cavitation floor, less the integration error (up to 1.3e-5 P_s seen at the default
// tolerances, where the floor's fade bends the rate); the load-pressure plant's |P_L| within P_s
// plus twice the spike of the piston's kinetic energy stopped by the oil column,
// v_max sqrt(4 beta m / V_t) (with the spool near centre a decelerating mass drives P_L past P_s,
// as on a real press: 3555 kg drove it 2.1 kPa past a 6.3 MPa supply).
void ExpectPhysical(const SignalLog& log, const Scenario& s, const std::string& replay) {
  for (const std::string& name : log.names()) {
    // A press cycle follows its own setpoints after the approach: its reference column is NaN.
    if (name == "reference_m" && std::holds_alternative<PressCycleOptions>(s.controller)) continue;
    for (double v : log.Column(name)) ASSERT_TRUE(std::isfinite(v)) << name << "\n" << replay;
  }
  double v_max = 0.0;
  for (double v : log.Column("velocity_m_s")) v_max = std::max(v_max, std::abs(v));
  if (const PlantParameters* p = s.paper_plant()) {
    const double spike_pa =
        v_max * std::sqrt(4.0 * p->bulk_modulus_pa * p->mass_kg / p->total_volume_m3);
    for (double v : log.Column("load_pressure_pa"))
      ASSERT_LE(std::abs(v), p->supply_pressure_pa + 2.0 * spike_pa) << replay;
    return;
  }
  const TwoChamberParameters& p = std::get<TwoChamberOptions>(s.plant).parameters;
  for (const char* name : {"cap_pressure_pa", "rod_pressure_pa"})
    for (double v : log.Column(name))
      ASSERT_GE(v, p.cavitation_pressure_pa - 1e-4 * p.supply_pressure_pa) << name << "\n"
                                                                           << replay;
}

// The step metrics against the signals they came from, by their definitions (README, Commands):
// a settling time means the response stays within 2 % of the step's change about its final
// value from then on; an oscillation wider than that band has none.
void ExpectMetricsAgreeWithTheSignals(const SignalLog& log, const Scenario& s, const RunMetrics& m,
                                      const std::string& replay) {
  const auto t = log.Column("t_s"), x = log.Column("position_m");
  if (m.settling_time_s) {
    const double final_m = m.oscillation ? m.oscillation->mean_m : x.back();
    const double band_m = 0.02 * std::abs(final_m - x.front());
    for (std::size_t i = 0; i < t.size(); ++i) {
      if (t[i] < *m.settling_time_s + s.output_step_s) continue;
      ASSERT_LE(std::abs(x[i] - final_m), band_m * (1 + 1e-9) + 1e-15)
          << "settled at " << *m.settling_time_s << " s but out of the band at " << t[i] << " s\n"
          << replay;
    }
  }
  if (m.oscillation && !m.settling_time_s && !m.unsettled) {
    const double band_m = 0.02 * std::abs(m.oscillation->mean_m - x.front());
    EXPECT_GT(m.oscillation->amplitude_m, band_m) << replay;
  }
}

// The samples the solvers are compared over: a press cycle's up to the tool's lift-off, the whole
// run for another loop. The cycle's return may end hunting about its target in a PWM count's dead
// band or a sustained swing (seed 25177's 8-bit PWM, 0.36 mm; seed 25388's position PD, 15 mm at
// 1.7 Hz, loops drawn again), whose phase the solvers' differences of 1e-9 m move by millimetres.
std::size_t CompareUntil(const SignalLog& log, const Scenario& s) {
  const auto x = log.Column("position_m");
  if (!std::holds_alternative<PressCycleOptions>(s.controller)) return x.size();
  const auto f = log.Column("external_force_n");
  std::size_t last = x.size();
  for (std::size_t i = 0; i < f.size(); ++i)
    if (f[i] > 0.0) last = i + 1;
  return last;
}

// dopri5 (auto's choice) against rk4 at a step small enough to be a reference: the positions
// agree at every output instant within two ADC counts (a count flipped by 1e-9 m moves one
// sample's command) and 1e-4 of the half stroke. The default tolerances (rtol 1e-6) bound each
// step's error, not the run's: continuous loops on two-chamber presses came to 3.9e-5 of the half
// stroke (6 um on 308 mm, against rk4 at 1e-6 s and dopri5 at rtol 1e-10, which agreed to 2e-10
// m). A press rk4 cannot step at 2.5e-6 s is skipped.
bool ExpectSolversAgree(const SignalLog& adaptive, Scenario s, const std::string& replay) {
  s.solver.method = SolverMethod::kRk4;
  for (double h_s : {1e-5, 2.5e-6}) {
    s.solver.fixed_step_s = h_s;
    s.solver.max_steps = 20'000'000;
    SignalLog fixed;
    try {
      fixed = Simulate(s).signals;
    } catch (const std::exception&) {
      continue;  // past rk4's stability limit at this step: try a smaller one
    }
    const auto a = adaptive.Column("position_m"), b = fixed.Column("position_m");
    EXPECT_EQ(a.size(), b.size()) << replay;
    double tol_m = 2.0 * AdcCount(s) + 1e-4 * HalfStroke(s);
    // A state feedback's pressure ADC flips a count as the position's does: Kpl / Kx of it.
    if (const auto* c = std::get_if<MicrocontrollerLawOptions>(&s.controller);
        c && c->law.kind == LawKind::kStateFeedback)
      tol_m += 2.0 * 2.0 * MakePlant(s)->ranges().supply_pressure_pa /
               ((1 << c->pressure_adc_bits) - 1) * std::abs(c->law.kpl_v_per_pa) /
               c->law.kx_v_per_m;
    double worst = 0.0;
    for (std::size_t i = 0; i < std::min({a.size(), b.size(), CompareUntil(adaptive, s)}); ++i)
      worst = std::max(worst, std::abs(a[i] - b[i]));
    EXPECT_LE(worst, tol_m) << "rk4 at " << h_s << " s\n" << replay;
    return true;
  }
  return false;
}

// The fixed-point firmware (firmware = true) against the float law it implements, where it can
// run the loop (gains its formats hold within 1 %; ADCs of 10 to 16 bits): the positions agree
// within three ADC counts and two PWM counts' worth of position, with or without a derivative
// (the velocity filter carries its remainder: within one Q8 count of the exact filter's; when it
// truncated toward zero, seed 25023's loop drawn again was 4 mm off on a 175 mm step).
// Returns whether it ran.
bool ExpectFirmwareAgrees(const SignalLog& float_law, Scenario s, const std::string& replay) {
  auto* pd = std::get_if<MicrocontrollerPdOptions>(&s.controller);
  if (pd == nullptr) return false;
  pd->firmware = true;
  try {
    const std::optional<FirmwareGains> gains = RunFirmwareGains(s);
    if (!gains) return false;
    for (const GainQuantization& q : gains->report)
      if (q.lossy()) return false;
  } catch (const std::invalid_argument&) {
    return false;  // a gain or a PWM beyond its format: refused at its key, never run
  }
  SignalLog fixed;
  try {
    fixed = Simulate(s).signals;
  } catch (const SimulationError& e) {
    ADD_FAILURE() << "the float law ran, the firmware stopped: " << e.what() << "\n" << replay;
    return false;
  }
  const auto a = float_law.Column("position_m"), b = fixed.Column("position_m");
  double worst = 0.0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i)
    worst = std::max(worst, std::abs(a[i] - b[i]));
  // A PWM count is a dead band of the loop: the float law and the firmware may rest at two
  // points of it, a PWM count over Kp apart.
  const double pwm_count_m = pd->output_limit_v / ((1 << pd->dac_bits) - 1) / pd->kp_v_per_m;
  EXPECT_LE(worst, 3.0 * AdcCount(s) + 2.0 * pwm_count_m) << "firmware = true\n" << replay;
  return true;
}

// The worst of each law over the presses, for the summary.
struct Worst {
  double relative = 0.0;      // |residual| / scale
  double of_tolerance = 0.0;  // |residual| / tolerance
  double tolerance = 0.0;     // tolerance / scale
  std::uint64_t seed = 0;
};

// Oil and energy conserved (balances.h), each law within its tolerance: the trapezoid's error bound
// on the output grid, plus what the solver's accepted steps may leave: each step's local error is
// within sqrt(n) (atol + rtol |y|) per state (the solver accepts an RMS norm of n weighted errors
// up to 1), so the run's is within (steps + 2) sqrt(n) step_error (the 2: the dense output's error
// in the first and last samples). The run is the press's again, by the method auto chose for it, on
// the balances' finer grid (a grid of its own would change auto's choice for a continuous loop,
// which weighs the stiffness against the output step). The two-chamber plant's laws leave out the
// stretches where a chamber's pressure lies in the cavitation band, where its bulk modulus fades
// and the oil's volume is no longer its liquid's. Returns the time left out.
double ExpectOilAndEnergyConserved(const SolverChoice& chosen, const random_press::PressDraw& d,
                                   std::map<std::string, Worst>& worst) {
  Scenario s = d.scenario;
  s.output_step_s = d.balance_step_s;
  s.solver.method = chosen.method;
  s.solver.spool_in_closed_form = chosen.spool_in_closed_form;
  random_press::PressDraw fine = d;
  fine.scenario = s;
  const std::string replay = Replay(fine);
  SimulationResult r;
  try {
    r = Simulate(s);
  } catch (const SimulationError& e) {
    ADD_FAILURE() << "the run stopped on the balances' grid: " << e.what() << "\n" << replay;
    return 0.0;
  }
  const std::unique_ptr<Plant> plant = MakePlant(s);
  const std::vector<StateInfo> states = IntegratedStates(*plant, MakeController(s, *plant));
  const StateVector atol = AbsoluteTolerances(s, states);
  const balances::StateTolerance tol{s.solver.relative_tolerance,
                                     {atol.begin(), atol.begin() + plant->states().size()}};
  const std::vector<balances::Balance> laws =
      s.paper_plant() ? balances::LoadPressureBalances(r.signals, *s.paper_plant(), tol)
                      : balances::TwoChamberBalances(
                            r.signals, std::get<TwoChamberOptions>(s.plant).parameters, tol);
  const double solver_steps =
      static_cast<double>(r.counters.steps + 2) * std::sqrt(static_cast<double>(states.size()));
  double skipped_s = 0.0;
  for (const balances::Balance& b : laws) {
    const double tolerance = b.quadrature_bound + solver_steps * b.step_error;
    EXPECT_LE(std::abs(b.residual), tolerance)
        << b.name << ": residual " << b.residual << " of " << b.scale << " moved ("
        << b.residual / b.scale << "), trapezoid bound " << b.quadrature_bound << ", solver bound "
        << solver_steps * b.step_error << " (" << r.counters.steps << " steps)\n"
        << replay;
    Worst& w = worst[b.name];
    if (std::abs(b.residual) / tolerance > w.of_tolerance)
      w = {std::max(w.relative, std::abs(b.residual) / b.scale), std::abs(b.residual) / tolerance,
           tolerance / b.scale, d.seed};
    else
      w.relative = std::max(w.relative, std::abs(b.residual) / b.scale);
    skipped_s = std::max(skipped_s, b.skipped_s);
  }
  return skipped_s;
}

struct Tally {
  int runs = 0, stopped = 0, compared = 0, firmware = 0, cavitated = 0;
  int energy_above_1e6 = 0;  // runs whose energy balance leaves more than 1e-6 of the work
  double energy_worst = 0.0;
  std::map<std::string, std::pair<int, int>> by_kind;  // runs, stopped
};

// Every property on one press; false when one failed (one replay is enough to go on).
bool CheckPress(const random_press::PressDraw& d, Tally& tally,
                std::map<std::string, Worst>& worst) {
  const std::string replay = Replay(d);
  auto& [kind_runs, kind_stopped] = tally.by_kind[KindOf(d.scenario)];
  ++tally.runs, ++kind_runs;
  SimulationResult r;
  try {
    r = Simulate(d.scenario);
  } catch (const SimulationError& e) {
    // A refusal is allowed (it names the time and the state); a crash or a NaN is not.
    ++tally.stopped, ++kind_stopped;
    EXPECT_NE(std::string(e.what()).find("t = "), std::string::npos) << e.what() << replay;
    return !::testing::Test::HasFailure();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not a simulation error: " << e.what() << "\n" << replay;
    return false;
  }
  ExpectPhysical(r.signals, d.scenario, replay);
  // The run's own energy balance (simulation/energy_balance.h). Its residual is what the
  // solver's accepted local errors move the stored energies by, the sum over the steps of
  // grad E . delta_n, at the scenario's tolerances (rtol 1e-6): within 1e-6 of the supply's work
  // on 764 of the 787 runs, 2.94e-5 at worst (1e-6 is out of reach there without tighter
  // tolerances; the examples meet it, energy_balance_test.cc).
  const double energy_share = std::abs(r.energy.balance_residual_j) / r.energy.pump_work_j;
  EXPECT_LE(energy_share, 5e-5) << "energy balance residual " << r.energy.balance_residual_j
                                << " J of " << r.energy.pump_work_j << " J\n"
                                << replay;
  tally.energy_worst = std::max(tally.energy_worst, energy_share);
  tally.energy_above_1e6 += energy_share > 1e-6;
  // A press cycle follows its reference on the approach alone: it has no step metrics to check.
  const RunMetrics m =
      ComputeMetrics(r.signals, d.scenario.reference, d.scenario.tracks_reference());
  ExpectMetricsAgreeWithTheSignals(r.signals, d.scenario, m, replay);
  tally.cavitated += ExpectOilAndEnergyConserved(r.solver, d, worst) > 0.0;
  tally.compared += ExpectSolversAgree(r.signals, d.scenario, replay);
  tally.firmware += ExpectFirmwareAgrees(r.signals, d.scenario, replay);
  return !::testing::Test::HasFailure();
}

TEST(RandomPress, EveryPressRunsPhysicallyAndItsMetricsAndSolversAgree) {
  const int n = PressCount();
  Tally tally;
  std::map<std::string, Worst> worst;
  // Each seed's press twice: with the loop RandomPress drew (its replays unchanged), and with one
  // of every kind drawn again (random_loop.h).
  for (int k = 0; k < n; ++k) {
    const std::uint64_t seed = random_press::SeedOf(k);
    if (!CheckPress(random_press::RandomPress(seed), tally, worst)) break;
    if (!CheckPress(random_press::RandomLoop(seed), tally, worst)) break;
  }
  // The generator makes runnable presses: most of them run, and most are compared.
  EXPECT_LE(tally.stopped, tally.runs / 10);
  EXPECT_GE(tally.compared, (tally.runs - tally.stopped) * 8 / 10);
  std::printf(
      "random presses: %d, %d loops, %d stopped by the simulator, %d against rk4, %d on the "
      "firmware\n",
      n, tally.runs, tally.stopped, tally.compared, tally.firmware);
  std::printf("  by kind, runs (stopped):");
  for (const auto& [kind, counts] : tally.by_kind)
    std::printf(" %s %d (%d)", kind.c_str(), counts.first, counts.second);
  std::printf(
      "\n  energy balance: worst |residual| %.3g of the supply's work, %d run(s) above 1e-6",
      tally.energy_worst, tally.energy_above_1e6);
  std::printf("\n  balances, worst |residual| / moved and / tolerance (%d cavitated in part):\n",
              tally.cavitated);
  for (const auto& [name, w] : worst)
    std::printf("    %-24s %.3g, %.3g of the tolerance %.3g (seed %llu)\n", name.c_str(),
                w.relative, w.of_tolerance, w.tolerance, static_cast<unsigned long long>(w.seed));
  RecordProperty("presses", n);
  RecordProperty("loops", tally.runs);
  RecordProperty("stopped", tally.stopped);
  RecordProperty("compared", tally.compared);
  RecordProperty("firmware", tally.firmware);
  if (random_press::CountsHold(n)) {
    EXPECT_GT(tally.firmware, 0);
  }
}

}  // namespace
}  // namespace hydroservo
