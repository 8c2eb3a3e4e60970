// Identification against data made from known plants (Ceres' curve_fitting pattern: known
// parameters, a fixed seed, check what comes back).

#include <cmath>
#include <random>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "identification/identify.h"
#include "io/csv_table.h"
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
                         double phase_shift) {
  MultisineShape shape = SchroederMultisine(PaperLines(), 1.0);
  for (Tone& t : shape.tones) t.phase_rad += phase_shift;
  const Reference u_of_t = Reference::Multisine(shape);
  IoRecord r;
  r.name = "synthetic";
  const int n = 20000;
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
  const IdentifyResult result = Identify({r}, {kEq11, -1});
  ExpectCoefficients(result.model, PaperEq11(), 1e-6);
  EXPECT_GT(result.fit_percent[0], 99.999);
}

TEST(Identification, ThirtyDecibelNoiseKeepsCoefficientsWithinOnePercent) {
  const IoRecord estimation = MultisineRecord(PaperEq11(), 30.0, 7, 0.0);
  const IoRecord validation = MultisineRecord(PaperEq11(), 30.0, 8, 1.0);
  const IdentifyResult result = Identify({estimation}, {kEq11, -1});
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
  EXPECT_LT(p.distortion_percent, 0.1);
  const std::vector<double> lines = ExcitedFrequencies(r, 2.0);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_NEAR(lines[0], 2.5, 1e-3);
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
      ReadRecord(path, "command_v", "position_m", min_samples);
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

}  // namespace
}  // namespace hydroservo
