// Identification against data made from known plants (Ceres' curve_fitting pattern: known
// parameters, a fixed seed, check what comes back).

#include <cmath>
#include <functional>
#include <random>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "identification/identify.h"
#include "identification/model_checks.h"
#include "io/csv_table.h"
#include "io/record_csv.h"
#include "linear/time_response.h"
#include "model/linearize.h"
#include "simulation/excitation.h"

namespace hydroservo {
namespace {

std::vector<double> PaperLines() {
  std::vector<double> f;
  for (double hz = 1.0; hz <= 6.0 + 1e-9; hz += 0.5) f.push_back(hz);
  return f;
}

// 20 s at 1 kHz of the paper's plant driven by a 1-6 Hz multisine; noise at snr_db on the output.
IoRecord MultisineRecord(const TransferFunction& plant, double snr_db, std::uint64_t seed,
                         double phase_shift, int n = 20000) {
  MultisineShape shape = SchroederMultisine(PaperLines(), 1.0);
  for (Tone& t : shape.tones) t.phase_rad += phase_shift;
  const Reference u_of_t = Reference::Multisine(shape);
  IoRecord r;
  r.name = "synthetic";
  for (int k = 0; k <= n; ++k) {
    r.t_s.push_back(k * 1e-3);
    r.u.push_back(u_of_t.Value(k * 1e-3));
  }
  r.y = ForcedResponse(plant, r.u, 1e-3).y;
  if (std::isfinite(snr_db)) {
    double mean = 0, spread = 0;
    for (double v : r.y) mean += v;
    mean /= static_cast<double>(r.y.size());
    for (double v : r.y) spread += (v - mean) * (v - mean);
    const double sigma =
        std::sqrt(spread / static_cast<double>(r.y.size())) / std::pow(10.0, snr_db / 20.0);
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> noise(0.0, sigma);
    for (double& v : r.y) v += noise(rng);
  }
  return r;
}

const ModelStructure kEq11{3, 0, true};

void ExpectCoefficients(const TransferFunction& got, const TransferFunction& want, double rel) {
  const TransferFunction g = got.Normalized(), w = want.Normalized();
  ASSERT_EQ(g.den().degree(), w.den().degree());
  for (int p = 0; p <= w.den().degree(); ++p)
    EXPECT_NEAR(g.den().coefficient(p), w.den().coefficient(p),
                rel * std::abs(w.den().coefficient(p)))
        << "s^" << p;
  for (int p = 0; p <= w.num().degree(); ++p)
    EXPECT_NEAR(g.num().coefficient(p), w.num().coefficient(p),
                rel * std::abs(w.num().coefficient(p)));
}

TEST(Identification, NoiseFreeDataGivesThePlantBack) {
  const IoRecord r = MultisineRecord(PaperEq11(), INFINITY, 1, 0.0);
  const IdentifyResult result = Identify({r}, {kEq11});
  ExpectCoefficients(result.model, PaperEq11(), 1e-6);
  EXPECT_GT(result.records[0].fit_percent, 99.999);
}

TEST(Identification, ThirtyDecibelNoiseKeepsCoefficientsWithinOnePercent) {
  const IoRecord estimation = MultisineRecord(PaperEq11(), 30.0, 7, 0.0);
  const IoRecord validation = MultisineRecord(PaperEq11(), 30.0, 8, 1.0);
  const IdentifyResult result = Identify({estimation}, {kEq11});
  ExpectCoefficients(result.model, PaperEq11(), 0.01);
  const double model_fit = FitPercent(validation.y, SimulateRecord(result.model, validation));
  const double true_fit = FitPercent(validation.y, SimulateRecord(PaperEq11(), validation));
  EXPECT_GT(model_fit, 90.0);
  EXPECT_GT(model_fit, true_fit - 0.5);  // within half a point of the true plant's own fit
}

TEST(Identification, SineTestGivesTheExactResponseAtItsFrequency) {
  const TransferFunction g = PaperEq11();
  IoRecord r;
  r.name = "sine";
  for (int k = 0; k <= 6000; ++k) {
    r.t_s.push_back(k * 1e-3);
    r.u.push_back(std::cos(2 * M_PI * 2.5 * k * 1e-3));
  }
  // The steady sinusoidal response plus the transient: after 2 s the transient is gone.
  r.y = ForcedResponse(g, r.u, 1e-3).y;
  const FrfPoint p = EstimateAt(r, 2.5, 2.0);
  // ZOH of the sampled cosine delays it by half a sample: compare with G(jw) e^{-jwT/2}
  // sinc-weighted, to the accuracy of that description (1e-4).
  const double w = 2 * M_PI * 2.5;
  const std::complex<double> expected = g.FrequencyResponse(w) * std::polar(1.0, -w * 5e-4);
  EXPECT_NEAR(std::abs(p.response) / std::abs(expected), 1.0, 1e-4);
  EXPECT_NEAR(std::arg(p.response / expected), 0.0, 1e-4);
  const std::vector<double> lines = ExcitedFrequencies(r, 2.0);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_NEAR(lines[0], 2.5, 1e-3);
  const Linearity linearity = AnalyzeLinearity(r, lines, 2.0);
  ASSERT_TRUE(linearity.defined);
  EXPECT_LT(linearity.distortion_percent, 0.1);
}

// Issue 32 item 10: a length with a large prime factor (100,003 is prime) made Eigen's FFT
// quadratic, some 1e10 operations here; its spectrum is taken over the longest cheap length below,
// and the lines, refined on the whole record, are the tones'.
TEST(Identification, LinesOfARecordWhoseLengthIsPrimeAreTheTones) {
  IoRecord r;
  r.name = "prime_length";
  for (int k = 0; k < 100003; ++k) {
    const double t = k * 1e-3;
    r.t_s.push_back(t);
    r.u.push_back(std::sin(2 * M_PI * 3.1 * t) + 0.5 * std::sin(2 * M_PI * 7.3 * t + 1.0));
  }
  r.y = r.u;
  const std::vector<double> lines = ExcitedFrequencies(r, 0.0);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_NEAR(lines[0], 3.1, 1e-5);
  EXPECT_NEAR(lines[1], 7.3, 1e-5);
}

TEST(IdentificationData, CsvErrorsNameTheFileTheLineAndTheColumn) {
  const std::string dir = ::testing::TempDir();
  const auto write = [&](const std::string& name, const std::string& text) {
    const std::string path = dir + "/" + name;
    FILE* f = std::fopen(path.c_str(), "w");
    std::fputs(text.c_str(), f);
    std::fclose(f);
    return path;
  };
  const auto error = [](const std::string& path, std::size_t min_samples = 2) {
    try {
      ReadRecord(path, RecordColumns{}, min_samples);
    } catch (const CsvError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  using ::testing::HasSubstr;
  const std::string nan = write("nan.csv", "t_s,command_v,position_m\n0,1,0\n0.001,NaN,0\n");
  EXPECT_THAT(error(nan), HasSubstr("nan.csv:3: column command_v: \"NaN\" is not a finite number"));
  const std::string missing = write("missing.csv", "t_s,u,position_m\n0,1,0\n");
  EXPECT_THAT(
      error(missing),
      HasSubstr("missing.csv:1: no column \"command_v\"; the columns are: t_s, u, position_m"));
  const std::string back =
      write("back.csv", "t_s,command_v,position_m\n0,1,0\n0.002,1,0\n0.001,1,0\n");
  EXPECT_THAT(error(back), HasSubstr("back.csv:4: column t_s: 0.001 does not increase"));
  const std::string ragged = write("ragged.csv", "t_s,command_v,position_m\n0,1\n");
  EXPECT_THAT(error(ragged), HasSubstr("ragged.csv:2: 2 fields, the header has 3"));
  const std::string few = write("few.csv", "t_s,command_v,position_m\n0,1,0\n0.001,1,0\n");
  EXPECT_THAT(error(few, 40), HasSubstr("few.csv: 2 samples; this fit needs at least 40"));
  EXPECT_THAT(error(dir + "/none.csv"), HasSubstr("none.csv: cannot open the data file"));
}

// Issue 10, item 5: a rig's position never starts at zero and its command carries the valve's
// null offset. The coefficients must come back as well as without the offsets, whatever the
// detrending: the fit estimates each record's start and input offset.
TEST(Identification, OffsetsInTheRecordLeaveTheCoefficientsAsWithout) {
  IoRecord r = MultisineRecord(PaperEq11(), INFINITY, 1, 0.0);
  for (double& y : r.y) y += 1.0;   // 10 mm, in eq. 11's centimetres
  for (double& u : r.u) u += 0.05;  // the plant saw u; the log shows u + 0.05 V
  for (DetrendMode mode :
       {DetrendMode::kNone, DetrendMode::kInitial, DetrendMode::kMean, DetrendMode::kLinear}) {
    SCOPED_TRACE(DetrendModeName(mode));
    const IdentifyResult result = Identify({r}, {kEq11, std::nullopt, mode});
    ExpectCoefficients(result.model, PaperEq11(), 1e-6);
    EXPECT_GT(result.records[0].fit_percent, 99.999);
  }
  const IdentifyResult initial = Identify({r}, {kEq11});
  EXPECT_DOUBLE_EQ(initial.records[0].removed.output_offset, 1.0);  // the record's first sample
  EXPECT_EQ(initial.records[0].removed.input_offset, 0.0);
  EXPECT_NEAR(initial.records[0].start.input_offset, -0.05, 1e-6);  // G (u_logged + c), c = -0.05
}

TEST(Identification, OffsetsWithNoiseKeepCoefficientsWithinOnePercent) {
  IoRecord r = MultisineRecord(PaperEq11(), 30.0, 7, 0.0);
  const IdentifyResult plain = Identify({r}, {kEq11});
  for (double& y : r.y) y += 1.0;
  for (double& u : r.u) u += 0.05;
  const IdentifyResult offset = Identify({r}, {kEq11});
  ExpectCoefficients(offset.model, PaperEq11(), 0.01);
  ExpectCoefficients(offset.model, plain.model, 1e-3);
}

TEST(Identification, DetrendTakesOutWhatItReports) {
  IoRecord r{"line", {0.0, 1.0, 2.0, 3.0}, {1.0, 2.0, 1.0, 2.0}, {5.0, 7.0, 9.0, 11.0}};
  IoRecord linear = r;
  const Removed l = Detrend(linear, DetrendMode::kLinear);
  EXPECT_NEAR(l.output_offset, 5.0, 1e-12);
  EXPECT_NEAR(l.output_slope_per_s, 2.0, 1e-12);
  for (double y : linear.y) EXPECT_NEAR(y, 0.0, 1e-12);
  IoRecord mean = r;
  EXPECT_DOUBLE_EQ(Detrend(mean, DetrendMode::kMean).input_offset, 1.5);
  IoRecord initial = r;
  const Removed i = Detrend(initial, DetrendMode::kInitial);
  EXPECT_EQ(i.output_offset, 5.0);
  EXPECT_EQ(i.input_offset, 0.0);  // a test's command starts with its excitation
  EXPECT_THROW(ParseDetrendMode("median"), std::invalid_argument);
}

// Issue 10, item 8: distortion on the non-excited lines of whole periods, against signals whose
// lines are known.
IoRecord Periodic(const std::function<double(double)>& u, const std::function<double(double)>& y,
                  double duration_s) {
  IoRecord r;
  r.name = "periodic";
  for (int k = 0; k * 1e-3 <= duration_s + 1e-9; ++k) {
    r.t_s.push_back(k * 1e-3);
    r.u.push_back(u(k * 1e-3));
    r.y.push_back(y(k * 1e-3));
  }
  return r;
}

TEST(Linearity, AMultisineThroughALinearPlantShowsNoDistortion) {
  const IoRecord r = MultisineRecord(PaperEq11(), INFINITY, 1, 0.0);
  const Linearity lin = AnalyzeLinearity(r, ExcitedFrequencies(r, 2.0), 2.0);
  ASSERT_TRUE(lin.defined) << lin.why_undefined;
  EXPECT_NEAR(lin.period_s, 2.0, 1e-12);  // the 0.5 Hz grid of 1, 1.5, ..., 6 Hz
  EXPECT_EQ(lin.periods, 9);
  EXPECT_LT(lin.distortion_percent, 1e-3);
  const IdentifyResult result = Identify({r}, {kEq11});
  for (const FrfPoint& p : result.frf) EXPECT_LT(p.distortion_percent, 1e-3);
}

TEST(Linearity, KnownHarmonicsAndALineBetweenTheExcitedOnesAreMeasured) {
  const double w = 2 * M_PI * 2.0;
  // A sine test whose output has 1 % of second and 0.5 % of third harmonic, and a drift.
  const IoRecord sine = Periodic([&](double t) { return std::cos(w * t); },
                                 [&](double t) {
                                   return 3.0 + 0.2 * t + std::sin(w * t) +
                                          0.01 * std::cos(2 * w * t) + 0.005 * std::sin(3 * w * t);
                                 },
                                 10.0);
  const Linearity s = AnalyzeLinearity(sine, {2.0}, 1.0);
  ASSERT_TRUE(s.defined);
  EXPECT_NEAR(s.distortion_percent, 100 * std::hypot(0.01, 0.005), 1e-4);
  // A multisine at 1 and 2 Hz (amplitudes 1 and 0.5) whose output also holds 0.02 at 3 Hz, a
  // line of its 1 s period that it does not excite.
  const auto u = [](double t) { return std::cos(2 * M_PI * t) + 0.5 * std::cos(4 * M_PI * t); };
  const IoRecord ms = Periodic(
      u, [&](double t) { return u(t) + 0.02 * std::cos(6 * M_PI * t); }, 12.0);
  const Linearity m = AnalyzeLinearity(ms, ExcitedFrequencies(ms, 2.0), 2.0);
  ASSERT_TRUE(m.defined);
  EXPECT_NEAR(m.period_s, 1.0, 1e-12);
  EXPECT_NEAR(m.distortion_percent, 100 * 0.02 / std::hypot(1.0, 0.5), 1e-4);
}

TEST(Linearity, NoiseComesFromThePeriodToPeriodScatter) {
  // White noise sigma on a linear output: each period's line has E|Y_p - Y|^2 = 4 sigma^2 / N
  // (N samples a period), the mean of P periods a P-th of it.
  const IoRecord clean = MultisineRecord(PaperEq11(), INFINITY, 1, 0.0);
  IoRecord noisy = clean;
  const double sigma = 1e-4;
  std::mt19937_64 rng(11);
  std::normal_distribution<double> noise(0.0, sigma);
  for (double& y : noisy.y) y += noise(rng);
  const std::vector<double> lines = ExcitedFrequencies(clean, 2.0);
  const Linearity lin = AnalyzeLinearity(noisy, lines, 2.0);
  ASSERT_TRUE(lin.defined);
  ASSERT_EQ(lin.periods, 9);
  // The excited lines' power by a plain DFT of the clean output over the same 9 periods.
  const std::size_t first = noisy.t_s.size() - 1 - 18000;
  double signal = 0.0;
  for (double f : lines) {
    std::complex<double> sum = 0.0;
    const double w = 2 * M_PI * 0.5 * std::round(f / 0.5);
    for (std::size_t i = first; i + 1 < clean.t_s.size(); ++i)
      sum += clean.y[i] * std::polar(1.0, -w * clean.t_s[i]);
    signal += std::norm(2.0 * sum / 18000.0);
  }
  const double expected = 100 * std::sqrt(static_cast<double>(lines.size()) * 4 * sigma * sigma /
                                          (2000.0 * 9) / signal);
  EXPECT_NEAR(lin.noise_percent / expected, 1.0, 0.25);
}

TEST(Linearity, AChirpHasNoDistortionToReport) {
  const Reference chirp = Reference::Chirp({0.0, 1.0, 1.0, 6.0, 20.0, 0.0});
  const IoRecord r = Periodic([&](double t) { return chirp.Value(t); },
                              [&](double t) { return chirp.Value(t); }, 20.0);
  const Linearity lin = AnalyzeLinearity(r, ExcitedFrequencies(r, 2.0), 2.0);
  EXPECT_FALSE(lin.defined);
  EXPECT_THAT(lin.why_undefined, ::testing::HasSubstr("not periodic"));
}

// Issue 10, item 11: what a record cannot resolve is refused.
TEST(Identification, LinesAboveNyquistAndANegativeSkipAreRefused) {
  const IoRecord r = MultisineRecord(PaperEq11(), INFINITY, 1, 0.0);
  EXPECT_NEAR(NyquistHz(r), 500.0, 1e-6);
  EXPECT_THROW(EstimateAt(r, 500.0, 2.0), std::invalid_argument);
  try {
    Identify({r}, {kEq11, -1.0});
    ADD_FAILURE() << "a negative --skip-s was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("--skip-s -1: must be >= 0 s"));
  }
}

// Issue 10, item 7: unstable starts are reflected (polystab), and what is left is warned about.
TEST(ModelChecks, ReflectionKeepsTheMagnitudeAndTheIntegrator) {
  // (s - 1)(s + 2) s: the pole at +1 goes to -1, the integrator stays.
  const TransferFunction g(Polynomial({3.0}), Polynomial::FromRoots({1.0, -2.0, 0.0}));
  const auto [stable, reflected] = ReflectUnstablePoles(g, {3, 0, true});
  EXPECT_EQ(reflected, 1);
  const std::vector<double> want = Polynomial::FromRoots({-1.0, -2.0, 0.0}).coefficients();
  ASSERT_EQ(stable.den().coefficients().size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i)
    EXPECT_NEAR(stable.den().coefficients()[i], want[i], 1e-12);
  for (double w : {0.3, 1.0, 7.0})
    EXPECT_NEAR(std::abs(stable.FrequencyResponse(w)), std::abs(g.FrequencyResponse(w)), 1e-12);
}

TEST(ModelChecks, UnstablePolesCancellationsAndAValidationDropAreWarned) {
  const ModelStructure integrating{2, 0, true}, plain{2, 0, false}, zero{2, 1, false};
  const TransferFunction with_integrator(Polynomial({1.0}), Polynomial::FromRoots({0.0, -1.0}));
  EXPECT_THAT(CheckModel(with_integrator, integrating, 95.0, 94.0), ::testing::IsEmpty());
  EXPECT_THAT(CheckModel(with_integrator, plain, 95.0, std::nullopt),
              ::testing::ElementsAre(::testing::HasSubstr("on the imaginary axis")));
  const TransferFunction unstable(Polynomial({1.0}), Polynomial::FromRoots({1.0, -2.0}));
  EXPECT_THAT(CheckModel(unstable, plain, 95.0, std::nullopt),
              ::testing::ElementsAre(::testing::HasSubstr("pole 1 is in the right half-plane")));
  const TransferFunction boundary(Polynomial({1.0}), Polynomial({1.0, 1e-3, 1.0}));  // zeta 5e-4
  EXPECT_THAT(CheckModel(boundary, plain, 95.0, std::nullopt),
              ::testing::ElementsAre(::testing::HasSubstr("damped less than 0.1 %")));
  const TransferFunction cancel(Polynomial::FromRoots({-1.03}),
                                Polynomial::FromRoots({-1.0, -5.0}));
  EXPECT_THAT(CheckModel(cancel, zero, 95.0, std::nullopt),
              ::testing::ElementsAre(::testing::HasSubstr("pole -1 and zero -1.03 nearly cancel")));
  const TransferFunction apart(Polynomial::FromRoots({-1.2}), Polynomial::FromRoots({-1.0, -5.0}));
  EXPECT_THAT(CheckModel(apart, zero, 95.0, 90.0), ::testing::IsEmpty());
  EXPECT_THAT(CheckModel(apart, zero, 95.0, 80.0),
              ::testing::ElementsAre(::testing::HasSubstr("more than 10 points below")));
}

// The README's identified loop (0, -67.1 +- 69.9j from 1-6 Hz), a fast real pole (seed 27310's
// order-4 choice had one at -5.2e5 rad/s from 38 rad/s of excitation), and a resonance of
// damping 0.005 at 391 rad/s from lines up to 120 rad/s (random press seed 25695).
TEST(ModelChecks, PolesTheExcitationCannotDetermineAreWarned) {
  const auto pair = [](double w, double zeta) { return Polynomial({1.0, 2.0 * zeta * w, w * w}); };
  const TransferFunction readme(Polynomial({102.4}), Polynomial({1.0, 134.3, 9394.0, 0.0}));
  EXPECT_THAT(PolesBeyondExcitation(readme, 2 * M_PI * 6.0), ::testing::IsEmpty());
  const TransferFunction fast(Polynomial({1.0}), Polynomial::FromRoots({0.0, -522501.0}));
  EXPECT_THAT(PolesBeyondExcitation(fast, 38.0),
              ::testing::ElementsAre(::testing::HasSubstr("pole -5.225e+05 (5.225e+05 rad/s)")));
  const TransferFunction ringing(Polynomial({1.0}), pair(391.0, 0.005));
  EXPECT_THAT(PolesBeyondExcitation(ringing, 120.0),
              ::testing::ElementsAre(::testing::HasSubstr("damping 0.005) lies 3.26 times")));
  // The same pair, well damped, or within three times the band: the lines around it pin it.
  EXPECT_THAT(PolesBeyondExcitation(TransferFunction(Polynomial({1.0}), pair(391.0, 0.5)), 120.0),
              ::testing::IsEmpty());
  EXPECT_THAT(PolesBeyondExcitation(ringing, 140.0), ::testing::IsEmpty());
}

TEST(ModelChecks, AnOverParameterizedFitOnStableDataStaysStableAndFitsAsTheTruePlant) {
  // Seven poles for a third-order plant: the Levy fit has unstable poles; the output-error fit
  // from their reflection, or from the padded lower structure, must come back stable and fit
  // the data about as well as the true plant does.
  const IoRecord r = MultisineRecord(PaperEq11(), 40.0, 3, 0.0, 8000);
  const ModelStructure seven{7, 0, true};
  const IdentifyResult result = Identify({r}, {seven});
  EXPECT_GT(result.reflected_start_poles, 0);
  std::vector<Complex> poles = result.model.Poles();
  for (const auto& p : poles) EXPECT_LE(p.real(), 0.0) << p;
  for (const auto& p : result.output_error_start.Poles()) EXPECT_LE(p.real(), 0.0) << p;
  // Within 3 points (96.6 against 99.0 %): 11 lines pin 7 poles only loosely.
  const double true_fit = FitPercent(r.y, SimulateFromEstimatedStart(PaperEq11(), r).y);
  EXPECT_GT(result.records[0].fit_percent, true_fit - 3.0);
}

}  // namespace
}  // namespace hydroservo
