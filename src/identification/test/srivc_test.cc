// Identification from records with any input: the time-domain (SRIVC) start, the state-variable
// filter under it, and the pipeline's choice of path.

#include "identification/srivc.h"

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "identification/delay.h"
#include "identification/identify.h"
#include "identification/state_variable_filter.h"
#include "linear/time_response.h"
#include "simulation/reference.h"

namespace hydroservo {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

// u(t) = t: through 1/(s + 1) from rest, x_f = t - 1 + e^-t, its derivative 1 - e^-t. A ramp is
// linear between samples, so the first-order hold is exact. A unit step held from t = 0 gives
// 1 - e^-t and e^-t, exactly with the zero-order hold.
TEST(StateVariableFilter, RampAndHeldStepThroughAFirstOrderFilterAreExact) {
  FilterRecursion ramp(0.01, Polynomial({1.0, 1.0}), Hold::kFirst);
  FilterRecursion step(0.01, Polynomial({1.0, 1.0}), Hold::kZero);
  double r[2], h[2];
  for (int k = 0; k <= 300; ++k) {
    const double t = 0.01 * k;
    ramp.Row(t, r);
    step.Row(1.0, h);
    if (k % 37 == 0) {
      EXPECT_NEAR(r[0], t - 1 + std::exp(-t), 1e-13);
      EXPECT_NEAR(r[1], 1 - std::exp(-t), 1e-13);
      EXPECT_NEAR(h[0], 1 - std::exp(-t), 1e-13);
      EXPECT_NEAR(h[1], std::exp(-t), 1e-13);
    }
    ramp.Advance(t, 0.01 * (k + 1));
    step.Advance(1.0, 1.0);
  }
}

// A record of `g` driven by a sequence of held steps (the valve commands of a rig's log), at
// 1 kHz, from rest; white noise of `noise_share` of the output's spread when asked.
IoRecord StepRecord(const TransferFunction& g, double duration_s, double noise_share,
                    double offset_m = 0.0) {
  IoRecord r;
  r.name = "steps.csv";
  for (int k = 0; k * 1e-3 <= duration_s + 1e-12; ++k) {
    const double t = k * 1e-3;
    r.t_s.push_back(t);
    r.u.push_back(t < 0.1 ? 0.0 : t < 0.6 ? 1.0 : t < 1.0 ? -0.5 : t < 1.5 ? 0.8 : 0.0);
  }
  r.y = SimulateRecord(g, r);
  double lo = r.y[0], hi = r.y[0];
  for (double v : r.y) lo = std::min(lo, v), hi = std::max(hi, v);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, noise_share * (hi - lo));
  for (double& v : r.y) v += offset_m + (noise_share > 0 ? noise(rng) : 0.0);
  return r;
}

// A stable second-order plant with a zero, 5 % overshoot region: b1 s + b0 over s^2 + a1 s + a0.
TransferFunction SecondOrder() {
  return TransferFunction(Polynomial({20.0, 4000.0}), Polynomial({1.0, 60.0, 4000.0}));
}

void ExpectCoefficientsNear(const TransferFunction& got, const TransferFunction& want,
                            double relative) {
  const TransferFunction g = got.Normalized(), w = want.Normalized();
  ASSERT_EQ(g.den().degree(), w.den().degree());
  ASSERT_EQ(g.num().degree(), w.num().degree());
  for (int k = 0; k <= w.den().degree(); ++k)
    EXPECT_NEAR(g.den().coefficient(k), w.den().coefficient(k),
                relative * std::abs(w.den().coefficient(k)) + 1e-12)
        << "s^" << k << " of the denominator";
  for (int k = 0; k <= w.num().degree(); ++k)
    EXPECT_NEAR(g.num().coefficient(k), w.num().coefficient(k),
                relative * std::abs(w.num().coefficient(k)) + 1e-12)
        << "s^" << k << " of the numerator";
}

TEST(Srivc, StepRecordsOfASecondOrderPlantGiveItsCoefficients) {
  const TransferFunction g = SecondOrder();
  // The records hold the input between samples and the filter reads it as linear: the start is
  // within a few 1e-3; the output-error fit, which simulates as the records were made, to 1e-6.
  const TransferFunction start = FitTimeDomain({StepRecord(g, 2.0, 0.0)}, {2, 1, false});
  ExpectCoefficientsNear(start, g, 1e-2);
  IdentifyOptions o{{2, 1, false}};
  const IdentifyResult r = Identify({StepRecord(g, 2.0, 0.0)}, o);
  EXPECT_TRUE(r.time_domain);
  EXPECT_THAT(r.time_domain_reason, HasSubstr("steps.csv: "));
  ExpectCoefficientsNear(r.model, g, 1e-6);
  EXPECT_GT(r.mean_fit_percent(), 99.99);
}

// A chirp is not periodic: in auto it takes the time-domain start with the frequency path's own
// reason and linearity (its lines are only checked now, which this cannot see: the time-domain
// result carries no lines either way); forced to the frequency path, its lines are estimated.
TEST(Srivc, AChirpInAutoTakesTheTimeDomainStartWithTheFrequencyPathsReason) {
  const TransferFunction g(Polynomial({9272.0}), Polynomial({1.0, 205.5, 10560.0, 0.0}));
  const Reference chirp = Reference::Chirp({0.0, 1.0, 1.0, 6.0, 20.0, 0.0});
  IoRecord rec;
  rec.name = "chirp.csv";
  for (int k = 0; k <= 20000; ++k) {
    rec.t_s.push_back(k * 1e-3);
    rec.u.push_back(chirp.Value(k * 1e-3));
  }
  rec.y = SimulateRecord(g, rec);
  const IdentifyResult r = Identify({rec}, IdentifyOptions{{3, 0, true}});
  EXPECT_TRUE(r.time_domain);
  EXPECT_THAT(r.time_domain_reason, HasSubstr("chirp.csv: the input is not periodic"));
  EXPECT_TRUE(r.frf.empty());
  ASSERT_EQ(r.records.size(), 1u);
  EXPECT_THAT(r.records[0].linearity.why_undefined, HasSubstr("not periodic over the record"));
  ExpectCoefficientsNear(r.model, g, 1e-6);
  IdentifyOptions frequency{{3, 0, true}};
  frequency.method = IdentifyMethod::kFrequency;
  EXPECT_GT(Identify({rec}, frequency).frf.size(), 10u);
}

// A reference held from t = 0 is all offset to a fit that estimates the offset and the start:
// refused, not a gain from nothing.
TEST(Srivc, AnInputThatNeverChangesIsRefused) {
  IoRecord rec;
  rec.name = "held.csv";
  for (int k = 0; k <= 2000; ++k) {
    rec.t_s.push_back(k * 1e-3);
    rec.u.push_back(0.039);
    rec.y.push_back(0.039 * (1.0 - std::exp(-5.0 * k * 1e-3)));
  }
  EXPECT_THAT(
      [&] {
        FitTimeDomain({rec}, {3, 0, false});
      },
      ThrowsMessage<std::invalid_argument>(HasSubstr("held.csv: the input is constant")));
}

TEST(Srivc, TheCylindersIntegratorStaysAtZero) {
  // The paper's eq. 11 read in SI: 9272 / (s^3 + 205.5 s^2 + 10560 s).
  const TransferFunction g(Polynomial({9272.0}), Polynomial({1.0, 205.5, 10560.0, 0.0}));
  IdentifyOptions o{{3, 0, true}};
  const IdentifyResult r = Identify({StepRecord(g, 2.0, 0.0)}, o);
  EXPECT_TRUE(r.time_domain);
  EXPECT_EQ(r.model.Normalized().den().coefficient(0), 0.0);
  ExpectCoefficientsNear(r.model, g, 1e-6);
}

TEST(Srivc, NoiseAndAnOffsetStillGiveTheCoefficients) {
  const TransferFunction g = SecondOrder();
  // 1 % white noise on the output and a 3 mm offset, which the initial-sample detrending takes
  // out up to that sample's noise; the estimates scatter by about the noise over sqrt(N).
  IdentifyOptions o{{2, 1, false}};
  const IdentifyResult r = Identify({StepRecord(g, 2.0, 0.01, 0.003)}, o);
  ExpectCoefficientsNear(r.model, g, 3e-2);
  EXPECT_GT(r.mean_fit_percent(), 95.0);
}

TEST(Srivc, ThePeriodicPathIsKeptForASineTest) {
  const TransferFunction g = SecondOrder();
  IoRecord r;
  r.name = "sine.csv";
  for (int k = 0; k <= 4000; ++k) {
    const double t = k * 1e-3;
    r.t_s.push_back(t);
    r.u.push_back(std::sin(2 * M_PI * 5 * t) + 0.5 * std::sin(2 * M_PI * 15 * t));
  }
  r.y = SimulateRecord(g, r);
  IdentifyOptions o{{2, 1, false}};
  const IdentifyResult periodic = Identify({r}, o);
  EXPECT_FALSE(periodic.time_domain);
  o.method = IdentifyMethod::kTime;
  const IdentifyResult time = Identify({r}, o);
  EXPECT_TRUE(time.time_domain);
  // Two methods on the same data: both must find the plant.
  ExpectCoefficientsNear(periodic.model, g, 1e-4);
  ExpectCoefficientsNear(time.model, g, 1e-4);
}

TEST(Srivc, TooFewSamplesAreRefused) {
  IoRecord r;
  r.name = "short.csv";
  for (int k = 0; k < 20; ++k) r.t_s.push_back(k * 1e-3), r.u.push_back(k > 5), r.y.push_back(0);
  EXPECT_THAT(
      [&] {
        FitTimeDomain({r}, {3, 0, true});
      },
      ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("too few")));
}

TEST(Srivc, ForcingTheFrequencyPathOnAStepRecordUsesIt) {
  IdentifyOptions o{{2, 1, false}};
  o.method = IdentifyMethod::kFrequency;
  EXPECT_FALSE(Identify({StepRecord(SecondOrder(), 2.0, 0.0)}, o).time_domain);
}

TEST(Srivc, ADeadTimeIsEstimatedToTheSample) {
  const TransferFunction g = SecondOrder();
  IoRecord r = StepRecord(g, 2.0, 0.0);
  r.y = SimulateRecord(g, DelayInput(r, 7));  // 7 ms between the command and its effect
  IdentifyOptions o{{2, 1, false}};
  o.estimate_delay = true;
  o.max_delay_s = 0.02;
  const IdentifyResult found = Identify({r}, o);
  EXPECT_EQ(found.delay_samples, 7);
  EXPECT_NEAR(found.delay_s, 0.007, 1e-12);
  ExpectCoefficientsNear(found.model, g, 1e-6);
  // Given instead of estimated, the same model.
  IdentifyOptions given{{2, 1, false}};
  given.delay_s = 0.007;
  const IdentifyResult fixed = Identify({r}, given);
  EXPECT_EQ(fixed.delay_samples, 7);
  ExpectCoefficientsNear(fixed.model, g, 1e-6);
}

TEST(Srivc, DelayedInputHoldsItsFirstValue) {
  IoRecord r;
  r.u = {1, 2, 3, 4, 5};
  EXPECT_EQ(DelayInput(r, 2).u, (std::vector<double>{1, 1, 1, 2, 3}));
  EXPECT_EQ(DelayInput(r, 0).u, r.u);
}

// A ramp up and back down (a press stroke's shape) and a step record of the same plant, fitted
// jointly, each record with its own start.
TEST(Srivc, RampAndStepRecordsFittedJointly) {
  const TransferFunction g = SecondOrder();
  IoRecord ramp;
  ramp.name = "ramp.csv";
  for (int k = 0; k <= 2000; ++k) {
    const double t = k * 1e-3;
    ramp.t_s.push_back(t);
    ramp.u.push_back(t < 0.2 ? 0.0 : t < 1.0 ? (t - 0.2) : std::max(0.0, 0.8 - 2 * (t - 1.0)));
  }
  ramp.y = SimulateRecord(g, ramp);
  IdentifyOptions o{{2, 1, false}};
  const IdentifyResult r = Identify({ramp, StepRecord(g, 2.0, 0.0)}, o);
  EXPECT_TRUE(r.time_domain);
  ASSERT_EQ(r.records.size(), 2u);
  ExpectCoefficientsNear(r.model, g, 1e-6);
}

TEST(Srivc, AnInputThatDoesNotMoveIsRefused) {
  IoRecord r;
  r.name = "still.csv";
  for (int k = 0; k < 2000; ++k) r.t_s.push_back(k * 1e-3), r.u.push_back(0.0), r.y.push_back(0.0);
  EXPECT_THAT(
      [&] {
        FitTimeDomain({r}, {2, 1, false});
      },
      ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("do not excite")));
}

}  // namespace
}  // namespace hydroservo
