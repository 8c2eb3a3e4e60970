// Issue 25, item 5: records as a rig logs them, with white noise on the logged input and output
// and offsets on both, identified against the transfer functions they are simulated from.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "identification/identify.h"
#include "io/record_csv.h"
#include "linear/transfer_function.h"
#include "simulation/excitation.h"
#include "simulation/reference.h"

namespace hydroservo {
namespace {

using ::testing::HasSubstr;

// What the rig's logger adds to what the plant saw: white noise of a share of each signal's RMS
// (the plant is driven by the clean command), and constant offsets.
struct Logging {
  double input_noise = 0.0, output_noise = 0.0;
  double input_offset = 0.0, output_offset = 0.0;
  std::uint64_t seed = 1;
};

double Rms(const std::vector<double>& x) {
  double mean = 0.0, sum = 0.0;
  for (double v : x) mean += v;
  mean /= static_cast<double>(x.size());
  for (double v : x) sum += (v - mean) * (v - mean);
  return std::sqrt(sum / static_cast<double>(x.size()));
}

// `g` driven by u(t) from rest, held between samples, at 1 kHz for duration_s, then logged.
IoRecord Logged(const TransferFunction& g, const std::function<double(double)>& u,
                double duration_s, const Logging& l) {
  IoRecord r;
  r.name = "rig.csv";
  for (int k = 0; k * 1e-3 <= duration_s + 1e-9; ++k) {
    r.t_s.push_back(k * 1e-3);
    r.u.push_back(u(k * 1e-3));
  }
  r.y = SimulateRecord(g, r);
  std::mt19937_64 rng(l.seed);
  std::normal_distribution<double> unit(0.0, 1.0);
  const double su = l.input_noise * Rms(r.u), sy = l.output_noise * Rms(r.y);
  for (double& v : r.u) v += l.input_offset + su * unit(rng);
  for (double& v : r.y) v += l.output_offset + sy * unit(rng);
  return r;
}

// The paper's sine-test lines, 1 to 6 Hz every 0.5 Hz (a 2 s period), Schroeder phases.
std::function<double(double)> Multisine(double amplitude) {
  std::vector<double> f;
  for (double hz = 1.0; hz <= 6.0 + 1e-9; hz += 0.5) f.push_back(hz);
  const Reference r = Reference::Multisine(SchroederMultisine(f, amplitude));
  return [r](double t) { return r.Value(t); };
}

// A 1 to 6 Hz sweep over 20 s, not repeated.
std::function<double(double)> Chirp(double amplitude) {
  const Reference r = Reference::Chirp({0.0, amplitude, 1.0, 6.0, 20.0, 0.0});
  return [r](double t) { return r.Value(t); };
}

// A random binary-like test: held levels in [-a, a] drawn every 50 ms after 0.1 s at rest, each
// followed by its opposite so that an integrating plant's position does not wander off.
std::function<double(double)> RandomSteps(double amplitude, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> level(-amplitude, amplitude);
  std::vector<double> levels(400);
  for (std::size_t i = 0; i < levels.size(); i += 2) levels[i + 1] = -(levels[i] = level(rng));
  return [levels](double t) {
    return t < 0.1 ? 0.0 : levels[static_cast<std::size_t>((t - 0.1) / 0.05) % levels.size()];
  };
}

// A step after 0.5 s.
std::function<double(double)> Step(double amplitude) {
  return [amplitude](double t) { return t < 0.5 ? 0.0 : amplitude; };
}

// The default plant's command to position in SI (102.6 m/s^3/V over the valve's pair and the
// cylinder's integrator), and that plant in a position loop of Kp = 200 V/m, reference to
// position (its DC gain 1).
TransferFunction OpenLoop() {
  return TransferFunction(Polynomial({102.6}), Polynomial({1.0, 134.0, 9400.0, 0.0}));
}
TransferFunction ClosedLoop() {
  return TransferFunction(Polynomial({20520.0}), Polynomial({1.0, 134.0, 9400.0, 20520.0}));
}

// Every true pole has an estimated one within `relative` of its magnitude (s = 0 exactly), and
// the gain b0 / a_first (the DC gain, or the velocity gain with the integrator) has its sign and
// lies within `relative`.
void ExpectPlant(const TransferFunction& got, const TransferFunction& want, double relative) {
  const std::vector<Complex> poles = got.Poles();
  for (const Complex& w : want.Poles()) {
    const auto nearest = std::min_element(poles.begin(), poles.end(), [&](Complex a, Complex b) {
      return std::abs(a - w) < std::abs(b - w);
    });
    ASSERT_NE(nearest, poles.end());
    EXPECT_LE(std::abs(*nearest - w), relative * std::abs(w))
        << "pole " << w << ", got " << *nearest;
  }
  const auto gain = [](const TransferFunction& g) {
    const TransferFunction n = g.Normalized();
    const int first = n.den().coefficient(0) == 0.0 ? 1 : 0;
    return n.num().coefficient(0) / n.den().coefficient(first);
  };
  EXPECT_GT(gain(got) * gain(want), 0.0) << "gain " << gain(got) << ", true " << gain(want);
  EXPECT_NEAR(gain(got) / gain(want), 1.0, relative);
}

struct Case {
  const char* name;
  TransferFunction plant;
  ModelStructure structure;
  std::function<double(double)> input;
  Logging logging;
};

// Inputs that are not periodic take the time-domain start in auto. With 1 % noise on the
// logged input, 2 % on the output, the valve's null offset and a position offset in the log,
// the poles and the gain must come back within 3 %: an SRIVC estimate from rest read the
// offsets as the plant's response and started the output-error fit in a negative-gain
// minimum (41 % fit on the open loop).
TEST(NoisyRecords, TimeDomainFitsOfNoisyOffsetRecordsGiveThePlant) {
  const Logging open{0.01, 0.02, 0.05, 0.01, 3}, closed{0.01, 0.02, 0.0005, 0.01, 4};
  const std::vector<Case> cases = {
      {"open loop, random steps", OpenLoop(), {3, 0, true}, RandomSteps(1.0, 5), open},
      {"open loop, chirp", OpenLoop(), {3, 0, true}, Chirp(1.0), open},
      {"closed loop, random steps", ClosedLoop(), {3, 0, false}, RandomSteps(0.005, 6), closed},
      {"closed loop, chirp", ClosedLoop(), {3, 0, false}, Chirp(0.005), closed},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const IoRecord r = Logged(c.plant, c.input, 20.0, c.logging);
    const IdentifyResult fit = Identify({r}, IdentifyOptions{c.structure});
    EXPECT_TRUE(fit.time_domain) << fit.time_domain_reason;
    ExpectPlant(fit.model, c.plant, 0.03);
    // As good as the true plant's own fit, to half a point: the noise is all that is left.
    const double true_fit = FitPercent(r.y, SimulateFromEstimatedStart(c.plant, r).y);
    EXPECT_GT(fit.mean_fit_percent(), true_fit - 0.5);
    EXPECT_TRUE(fit.warnings.empty()) << fit.warnings.front();
  }
}

// A multisine logged with 0.5 to 2 % noise on the command and the position is periodic: the
// frequency path takes it (1 % input noise sent it to the time-domain start before, whose
// model then depended on the start being right). A step, a sweep and a random log, with the
// same noise, are not.
TEST(NoisyRecords, PeriodicityIsJudgedWithTheRecordsNoise) {
  for (const auto& [input_noise, output_noise] :
       std::vector<std::pair<double, double>>{{0.005, 0.005}, {0.01, 0.02}, {0.02, 0.02}}) {
    SCOPED_TRACE(::testing::Message() << "noise " << input_noise << " / " << output_noise);
    const IoRecord r =
        Logged(OpenLoop(), Multisine(1.0), 20.0, {input_noise, output_noise, 0.05, 0.01, 8});
    const double skip_s = SkipFor(r, std::nullopt);
    const Linearity lin = AnalyzeLinearity(r, ExcitedFrequencies(r, skip_s), skip_s);
    ASSERT_TRUE(lin.defined) << lin.why_undefined;
    EXPECT_NEAR(lin.period_s, 2.0, 1e-6);
    const IdentifyResult fit = Identify({r}, IdentifyOptions{{3, 0, true}});
    EXPECT_FALSE(fit.time_domain) << fit.time_domain_reason;
    ExpectPlant(fit.model, OpenLoop(), 0.03);
  }
  const std::vector<std::pair<const char*, std::function<double(double)>>> aperiodic = {
      {"step", Step(1.0)}, {"chirp", Chirp(1.0)}, {"random steps", RandomSteps(1.0, 9)}};
  for (const auto& [name, input] : aperiodic) {
    SCOPED_TRACE(name);
    const IoRecord r = Logged(OpenLoop(), input, 20.0, {0.02, 0.02, 0.05, 0.01, 10});
    const double skip_s = SkipFor(r, std::nullopt);
    EXPECT_FALSE(AnalyzeLinearity(r, ExcitedFrequencies(r, skip_s), skip_s).defined);
    const IdentifyResult fit = Identify({r}, IdentifyOptions{{3, 0, true}});
    EXPECT_TRUE(fit.time_domain);
    EXPECT_THAT(fit.time_domain_reason, HasSubstr("not periodic"));
  }
}

// A fit that ends far from its time-domain start is warned about, not printed as a good model:
// the negative-gain model the output-error fit reached from the old start's estimate of an
// open-loop record with a 0.05 V offset (41 % fit) against the true plant, and the true plant
// against itself.
TEST(NoisyRecords, AFitFarFromItsTimeDomainStartIsWarned) {
  const IoRecord r = Logged(OpenLoop(), RandomSteps(1.0, 5), 20.0, {0.01, 0.02, 0.05, 0.01, 3});
  const TransferFunction wrong(Polynomial({-0.465}), Polynomial({1.0, 0.0, 2.01, 0.0}));
  const std::optional<std::string> w = StartDisagreement({r}, OpenLoop(), wrong);
  ASSERT_TRUE(w.has_value());
  EXPECT_THAT(*w, HasSubstr("rig.csv: the time-domain start (SRIVC) and the output-error fit "
                            "disagree"));
  EXPECT_FALSE(StartDisagreement({r}, wrong, wrong).has_value());
  EXPECT_FALSE(StartDisagreement({r}, OpenLoop(), OpenLoop()).has_value());
}

}  // namespace
}  // namespace hydroservo
