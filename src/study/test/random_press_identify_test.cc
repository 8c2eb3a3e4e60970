// The property suite's identify check: on a sample of the random presses (random_loop.h) with a
// sampled PD or PID, a closed-loop record of a small multisine about mid-stroke (reference in,
// position out, noise on the position) identifies a model of the loop whose frequency response
// agrees with the linear closed loop over the excited band. A failure prints the seed, the
// multisine and the press's scenario as TOML, as random_press_test.cc does.

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <cstdio>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include <gtest/gtest.h>

#include "identification/identify.h"
#include "linear/pole_placement.h"
#include "simulation/components.h"
#include "simulation/excitation.h"
#include "simulation/simulation_error.h"
#include "simulation/simulator.h"
#include "study/loop_models.h"
#include "study/test/press_suite.h"
#include "study/test/random_loop.h"

namespace hydroservo {
namespace {

using random_press::KindOf;
using random_press::Replay;

constexpr int kIdentifyEvery = 5;
// Lines at these multiples of a base 0.2 w_c: 0.2 to 2.2 w_c, the loop's band about its crossover.
constexpr std::array<int, 7> kHarmonics{1, 2, 3, 4, 6, 8, 11};
constexpr int kPeriods = 4;  // measured, after one to settle
// Presses whose record would hold more samples are left out (counted): the cost of a slow loop
// sampled fast.
constexpr double kMaxControllerSamples = 2e5;

// The agreement asked of the identified loop, |T_id - T| / |T| at each excited line, against the
// nearest of the plant's linear models (the two-chamber plant's extending and retracting: a
// multisine about rest drives both, its record lies between them). Measured: 0.2 at the CI size,
// 0.374 over the first 24 sampled every 10th seed of 2000; sampled every 5th, 2000 presses fail on
// seed 25695 (0.88, a fit of 88 % with a pole pair at 391 rad/s and a damping ratio of 0.005:
// open, README "Random presses"). What it allows: a third-order fit with a dead time of a
// loop of higher order (valve, oil column, derivative filter and the sampled delay near the
// band's top: seed 25180's 750 Hz PID came to 0.22 without the dead time, 0.13 with it), the
// hold taken as half a sample of delay (its gain sinc(w T / 2) is above 0.999 at 2.2 w_c <=
// 2 pi / (36 T)), the orifice's and the chamber volumes' nonlinearity over a 2 % stroke
// excursion, and the ADC's and the noise's share of each line. So it catches a loop gain 30 %
// low (0.58 on seed 25290) but not 10 % (0.2 against 0.198 on the CI sample): a coarse check.
constexpr double kAgreement = 0.4;
constexpr double kLeastFitPercent = 80.0;

// The sampled PD or PID: u = Kp e + I - Kd v on the measured position, I_k = I_{k-1} + Ki T e_{k-1}
// and v the filtered difference v_k = a v_{k-1} + (1 - a) (x_k - x_{k-1}) / T (control_law.cc,
// filtered_difference.h), their z-transforms at z = e^{j w T}; the command then delayed by d
// samples and held, (d + 1/2) T.
struct SampledLoop {
  double kp, ki, kd, filter_s, period_s, delay_s;
};

SampledLoop LoopOf(const Scenario& s) {
  if (const auto* pd = std::get_if<MicrocontrollerPdOptions>(&s.controller))
    return {pd->kp_v_per_m,      0.0,
            pd->kd_v_s_per_m,    pd->derivative_filter_time_constant_s,
            pd->sample_period_s, (pd->delay_samples + 0.5) * pd->sample_period_s};
  const auto& l = std::get<MicrocontrollerLawOptions>(s.controller);
  return {l.law.kp_v_per_m,   l.law.ki_v_per_m_s,
          l.law.kd_v_s_per_m, l.derivative_filter_time_constant_s,
          l.sample_period_s,  (l.delay_samples + 0.5) * l.sample_period_s};
}

// The linear closed loop from the reference to the position at w on plant model g.
std::complex<double> ClosedLoop(const TransferFunction& g, const SampledLoop& c, double w) {
  const std::complex<double> j(0.0, 1.0), z_inv = std::exp(-j * w * c.period_s);
  const double a = c.filter_s > 0.0 ? std::exp(-c.period_s / c.filter_s) : 0.0;
  const std::complex<double> integral = c.ki * c.period_s * z_inv / (1.0 - z_inv);
  const std::complex<double> velocity =
      (1.0 - a) * (1.0 - z_inv) / (c.period_s * (1.0 - a * z_inv));
  const std::complex<double> plant = g.FrequencyResponse(w) * std::exp(-j * w * c.delay_s);
  return (c.kp + integral) * plant / (1.0 + (c.kp + integral + c.kd * velocity) * plant);
}

struct Found {
  int identified = 0, refused = 0, warned = 0, poor_fit = 0, slow = 0;
  double worst = 0.0;
  std::uint64_t worst_seed = 0;
  std::string first_refusal;
};

void IdentifyLoop(const random_press::PressDraw& press, Found& found) {
  random_press::PressDraw d = press;
  Scenario& s = d.scenario;
  const double w_c = d.design.crossover_rad_s, pi = std::acos(-1.0);
  const double base_hz = 0.2 * w_c / (2.0 * pi), period_s = 1.0 / base_hz;
  s.duration_s = (kPeriods + 1) * period_s;
  if (s.duration_s / d.design.sample_period_s > kMaxControllerSamples) {
    ++found.slow;
    return;
  }
  // Coulomb friction's tanh about zero speed is a dead band the small excitation would sit in
  // (the identification tests leave it out for the same reason); the loop is what is asked of.
  std::visit(
      [](auto& p) {
        if constexpr (std::is_same_v<std::decay_t<decltype(p)>, PlantParameters>)
          p.coulomb_friction_n = 0.0;
        else
          p.parameters.coulomb_friction_n = 0.0;
      },
      s.plant);
  const double half_stroke_m = MakePlant(s)->ranges().half_stroke_m;
  const double adc_m = 2.0 * half_stroke_m / ((1 << s.sensor.adc_bits) - 1);
  // 2 % of the half stroke, at least 20 ADC counts.
  const double peak_m = std::max(0.02 * half_stroke_m, 20.0 * adc_m);
  std::vector<double> lines_hz;
  for (int h : kHarmonics) lines_hz.push_back(h * base_hz);
  MultisineShape shape = SchroederMultisine(lines_hz, peak_m);
  s.reference = Reference::Multisine(shape);
  // 40 samples a period of the highest line.
  s.output_step_s = 1.0 / (40.0 * lines_hz.back());
  // A multisine has no scenario file form: the replay is the press's, with its lines named.
  std::string replay = "a multisine of " + std::to_string(peak_m * 1e3) + " mm peak at " +
                       std::to_string(lines_hz.front()) + " Hz times {1, 2, 3, 4, 6, 8, 11}, " +
                       "Coulomb friction 0, on " + Replay(press);
  SimulationResult run;
  try {
    run = Simulate(s);
  } catch (const SimulationError& e) {
    ADD_FAILURE() << "the multisine run stops: " << e.what() << "\n" << replay;
    return;
  }
  IoRecord r;
  r.name = "seed " + std::to_string(d.seed);
  const auto t = run.signals.Column("t_s"), ref = run.signals.Column("reference_m"),
             x = run.signals.Column("position_m");
  // The record starts after the first period: the chambers fill from tank pressure at t = 0, a
  // transient no linear model of the loop has.
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] < period_s - 1e-9 * period_s) continue;
    r.t_s.push_back(t[i] - period_s);
    r.u.push_back(ref[i]);
    r.y.push_back(x[i]);
  }
  // A logger's white noise of 1 % of the excitation's peak on the position.
  std::mt19937_64 rng(d.seed);
  std::normal_distribution<double> noise(0.0, 0.01 * peak_m);
  for (double& y : r.y) y += noise(rng);
  IdentifyOptions o{{3, 1, false}};
  o.skip_s = 0.0;
  o.estimate_delay = true;
  o.max_delay_s = 4.0 * LoopOf(s).delay_s;
  IdentifyResult fit;
  try {
    fit = Identify({r}, o);
  } catch (const std::invalid_argument& e) {
    ++found.refused;
    if (found.first_refusal.empty())
      found.first_refusal = "seed " + std::to_string(d.seed) + ": " + e.what();
    return;
  }
  if (!fit.warnings.empty()) {
    ++found.warned;  // identify doubts it: not a confident model to hold to the tolerance
    return;
  }
  // A fit below 80 % (the noise alone leaves 99 %) says the record is no linear loop's: a 10-bit
  // ADC's 3.7 mm counts on seed 25060's 1.9 m stroke left 16 %. Not a model to hold to anything.
  if (fit.mean_fit_percent() < kLeastFitPercent) {
    ++found.poor_fit;
    return;
  }
  ++found.identified;
  const SampledLoop c = LoopOf(s);
  const std::vector<LoopModel> models = PositionLoopModels(s, {0.0});
  double worst = 0.0;
  for (double f_hz : lines_hz) {
    const double w = 2.0 * pi * f_hz;
    const std::complex<double> id =
        fit.model.FrequencyResponse(w) * std::exp(std::complex<double>(0.0, -w * fit.delay_s));
    double nearest = std::numeric_limits<double>::infinity();
    for (const LoopModel& m : models) {
      const std::complex<double> want = ClosedLoop(m.plant, c, w);
      nearest = std::min(nearest, std::abs(id - want) / std::abs(want));
    }
    worst = std::max(worst, nearest);
  }
  EXPECT_LE(worst, kAgreement) << "identified " << fit.model.ToString() << " (fit "
                               << fit.mean_fit_percent() << " %)\n"
                               << replay;
  if (worst > found.worst) found.worst = worst, found.worst_seed = d.seed;
}

TEST(RandomPressIdentify, AClosedLoopRecordIdentifiesTheLinearLoop) {
  const int n = random_press::PressCount();
  // Every seed when fewer than the Release tree's presses are drawn (the sanitizer tree's 40):
  // every 5th of those held no sampled PD or PID to identify.
  const int every = n >= 400 ? kIdentifyEvery : 1;
  Found found;
  for (int k = 0; k < n && !HasFailure(); k += every) {
    const random_press::PressDraw d = random_press::RandomLoop(random_press::SeedOf(k));
    const std::string kind = KindOf(d.scenario);
    if (kind != "pd_microcontroller" && kind != "pid_microcontroller") continue;
    IdentifyLoop(d, found);
  }
  std::printf(
      "identify on random presses: %d identified, %d refused, %d warned, %d fit below %g %%, %d "
      "too "
      "slow to record; "
      "worst |T_id - T| / |T| %.3g (seed %llu)%s%s\n",
      found.identified, found.refused, found.warned, found.poor_fit, kLeastFitPercent, found.slow,
      found.worst, static_cast<unsigned long long>(found.worst_seed),
      found.first_refusal.empty() ? "" : "; first refusal: ", found.first_refusal.c_str());
  RecordProperty("identified", found.identified);
  RecordProperty("refused", found.refused);
  if (random_press::CountsHold(n)) {
    EXPECT_GT(found.identified, 0);
  }
}

}  // namespace
}  // namespace hydroservo
