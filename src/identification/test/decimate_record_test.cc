// Long records thinned for the fits (issue 32 item 10): the anti-alias averages shift neither
// signal in time, and a fit on the decimated record agrees with the fit on every sample.

#include "identification/decimate_record.h"

#include <cmath>
#include <random>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "identification/identify.h"

namespace hydroservo {
namespace {

using ::testing::HasSubstr;

// A ramp's centred average is the ramp at the centre, and a held input's mean over the new hold
// interval is what the samples hold on average: neither signal moves in time.
TEST(DecimateRecord, AveragesKeepARampAndAHeldInputsMeanInPlace) {
  IoRecord r;
  r.name = "ramp";
  for (int k = 0; k < 1003; ++k) {
    r.t_s.push_back(k * 1e-3);
    r.u.push_back(k % 4 < 2 ? 1.0 : -3.0);  // held 2 samples at 1, 2 at -3: mean -1 over 4
    r.y.push_back(2.0 + 0.5 * k * 1e-3);
  }
  const IoRecord d = DecimateRecord(r, 4);
  ASSERT_EQ(d.t_s.size(), 251u);  // samples 0, 4, ..., 1000
  for (std::size_t k = 0; k < d.t_s.size(); ++k) {
    EXPECT_DOUBLE_EQ(d.t_s[k], r.t_s[4 * k]);
    EXPECT_NEAR(d.y[k], 2.0 + 0.5 * d.t_s[k], 1e-12);
  }
  for (std::size_t k = 0; k + 1 < d.t_s.size(); ++k) EXPECT_NEAR(d.u[k], -1.0, 1e-15);
  EXPECT_NEAR(d.u.back(), (1.0 + 1.0 - 3.0) / 3.0, 1e-15);  // samples 1000..1002
  EXPECT_NEAR(DecimatedBandTopRadS(d), 0.2 * M_PI / 4e-3, 1e-9);
}

TEST(DecimateRecord, FactorBringsTheSamplesBelowTheCapAndSkipsAnUnevenRecord) {
  IoRecord r;
  for (int k = 0; k < 1000; ++k) r.t_s.push_back(k * 1e-3), r.u.push_back(0), r.y.push_back(0);
  EXPECT_EQ(FitDecimation({r}, 1000), 1u);
  EXPECT_EQ(FitDecimation({r}, 999), 2u);
  EXPECT_EQ(FitDecimation({r, r}, 300), 7u);  // 2000 samples: 286 of each record at 7
  // A short record beside a long one would keep a sample or two (the band check read past it),
  // and records at two rates have no one band: neither is decimated.
  IoRecord short_record;
  for (int k = 0; k < 50; ++k)
    short_record.t_s.push_back(k * 1e-3), short_record.u.push_back(0), short_record.y.push_back(0);
  IoRecord long_record;
  for (int k = 0; k < 10000; ++k)
    long_record.t_s.push_back(k * 1e-3), long_record.u.push_back(0), long_record.y.push_back(0);
  EXPECT_EQ(FitDecimation({long_record}, 100), 100u);
  EXPECT_EQ(FitDecimation({short_record, long_record}, 100), 1u);
  IoRecord slower = long_record;
  for (double& t : slower.t_s) t *= 2.0;
  EXPECT_EQ(FitDecimation({long_record, slower}, 1000), 1u);
  EXPECT_EQ(FitDecimation({long_record, long_record}, 1000), 20u);
  r.t_s.back() += 0.5e-3;
  EXPECT_EQ(FitDecimation({r}, 999), 1u);
}

// A broadband log as a rig records it: a random binary command held 1 to 20 samples at 1 kHz
// through G, plus white noise of 0.5 % of the command.
IoRecord BroadbandRecord(const TransferFunction& g, std::size_t samples) {
  std::mt19937_64 rng(23497);
  std::uniform_int_distribution<int> hold(1, 20);
  std::normal_distribution<double> noise(0.0, 0.005);
  IoRecord r;
  r.name = "broadband.csv";
  double level = 1.0;
  int left = 0;
  for (std::size_t k = 0; k < samples; ++k) {
    if (left-- == 0) level = -level, left = hold(rng) - 1;
    r.t_s.push_back(static_cast<double>(k) * 1e-3);
    r.u.push_back(level);
  }
  r.y = SimulateRecord(g, r);
  for (double& y : r.y) y += noise(rng);
  return r;
}

// The decimated fit (by 6, to 167 Hz) against the fit on every sample and against the plant:
// the poles, 5 and 20 rad/s, agree within a fraction of a percent.
TEST(DecimatedIdentify, PolesAgreeWithTheFitOnEverySample) {
  const TransferFunction g(Polynomial({100.0}), Polynomial({1.0, 25.0, 100.0}));
  const std::vector<IoRecord> records{BroadbandRecord(g, 300'000)};
  IdentifyOptions o;
  o.structure = {2, 0, false};
  const IdentifyResult full = Identify(records, o);
  o.fit_samples_at_most = 50'000;
  const IdentifyResult fast = Identify(records, o);
  EXPECT_EQ(full.decimation, 1u);
  EXPECT_TRUE(full.decimation_note.empty());
  EXPECT_EQ(fast.decimation, 6u);
  EXPECT_THAT(fast.decimation_note,
              HasSubstr("fitted on one sample in 6 (166.667 Hz, 50000 of 300000 samples"));
  EXPECT_EQ(fast.records.front().samples, 50'000u);
  const auto sorted = [](std::vector<Complex> p) {
    std::sort(p.begin(), p.end(), [](Complex a, Complex b) { return a.real() > b.real(); });
    return p;
  };
  const std::vector<Complex> p_full = sorted(full.model.Poles()),
                             p_fast = sorted(fast.model.Poles());
  const double truth[] = {-5.0, -20.0};
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(p_fast[i].real() / p_full[i].real(), 1.0, 0.005) << i;
    EXPECT_NEAR(p_full[i].real() / truth[i], 1.0, 0.005) << i;
    EXPECT_NEAR(p_fast[i].imag(), 0.0, 1e-9);
  }
  EXPECT_NEAR(fast.model.DcGain(), 1.0, 0.005);
  // The fit % is the decimated record's, whose output the window averaged: less of its noise.
  EXPECT_GT(fast.mean_fit_percent(), full.mean_fit_percent());
  EXPECT_LT(fast.mean_fit_percent(), 100.0);
}

// A pole beyond the decimated band (400 rad/s, where every 20th sample of 1 kHz shows up to
// 31 rad/s) is not pinned down there: the fit is made on every sample, and says why.
TEST(DecimatedIdentify, APoleBeyondTheDecimatedBandIsFittedOnEverySample) {
  const TransferFunction g(Polynomial({2000.0}), Polynomial({1.0, 405.0, 2000.0}));
  const std::vector<IoRecord> records{BroadbandRecord(g, 100'000)};
  IdentifyOptions o;
  o.structure = {2, 0, false};
  o.fit_samples_at_most = 5'000;
  const IdentifyResult r = Identify(records, o);
  EXPECT_EQ(r.decimation, 1u);
  EXPECT_THAT(r.decimation_note, HasSubstr("fitted on all 100000 samples"));
  std::vector<Complex> p = r.model.Poles();
  std::sort(p.begin(), p.end(), [](Complex a, Complex b) { return a.real() > b.real(); });
  EXPECT_NEAR(p[0].real(), -5.0, 0.05);
  EXPECT_NEAR(p[1].real(), -400.0, 4.0);
}

}  // namespace
}  // namespace hydroservo
