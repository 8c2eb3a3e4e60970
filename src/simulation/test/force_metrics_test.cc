#include "simulation/force_metrics.h"

#include <array>
#include <cmath>

#include <gtest/gtest.h>

namespace hydroservo {
namespace {

// A made-up press record on a 10 ms grid: the piston force ramps 0 -> 5100 N over 1 s and holds;
// the workpiece sees 20 N less. With a 5000 N setpoint and a 50 N band the dwell starts where the
// ramp passes 4950 N, t = 4950 / 5100 s rounded up to the grid (0.98 s), and its mean and worst
// error follow from the ramp by hand.
SignalLog PressRecord() {
  SignalLog log(
      {"t_s", "cap_pressure_pa", "rod_pressure_pa", "piston_force_n", "external_force_n"});
  for (int k = 0; k <= 200; ++k) {
    const double t = 0.01 * k;
    const double f = 5100.0 * std::min(t, 1.0);
    const std::array<double, 5> row{t, 1e6 + 4e6 * std::min(t, 1.0), 3e6 - 1e6 * std::sin(t), f,
                                    f - 20.0};
    log.Append(row);
  }
  return log;
}

TEST(ForceMetrics, PeaksOfAPressRecord) {
  const auto m = ComputeForceMetrics(PressRecord(), std::nullopt);
  ASSERT_TRUE(m.has_value());
  EXPECT_DOUBLE_EQ(m->max_cap_pressure_pa, 5e6);
  EXPECT_DOUBLE_EQ(m->max_rod_pressure_pa, 3e6);  // sin(t) >= 0 on [0, 2]: the largest at t = 0
  EXPECT_DOUBLE_EQ(m->min_chamber_pressure_pa, 1e6);
  EXPECT_DOUBLE_EQ(m->max_abs_piston_force_n, 5100.0);
  EXPECT_FALSE(m->dwell.has_value());
}

TEST(ForceMetrics, TheDwellStartsInTheBandAndAveragesOverItsLength) {
  const auto m = ComputeForceMetrics(PressRecord(), DwellWindow{5000.0, 50.0, 0.5});
  ASSERT_TRUE(m.has_value() && m->dwell.has_value());
  const DwellMetrics& d = *m->dwell;
  EXPECT_NEAR(d.start_s, 0.98, 1e-12);
  EXPECT_NEAR(d.covered_s, 0.5, 1e-12);
  // Samples 0.98, 0.99 on the ramp (4998, 5049), then 49 at 5100: 51 samples.
  const double piston_mean = (4998.0 + 5049.0 + 49 * 5100.0) / 51;
  EXPECT_NEAR(d.mean_piston_force_n, piston_mean, 1e-9);
  EXPECT_NEAR(d.mean_external_force_n, piston_mean - 20.0, 1e-9);
  EXPECT_NEAR(d.max_external_force_error_n, 80.0, 1e-9);  // 5100 - 20 - 5000
}

TEST(ForceMetrics, NoDwellWhenTheForceNeverReachesTheBand) {
  const auto m = ComputeForceMetrics(PressRecord(), DwellWindow{8000.0, 50.0, 0.5});
  ASSERT_TRUE(m.has_value());
  EXPECT_FALSE(m->dwell.has_value());
}

TEST(ForceMetrics, NoneForAPlantWithoutChambers) {
  SignalLog log({"t_s", "position_m", "load_pressure_pa"});
  log.Append(std::array<double, 3>{0.0, 0.0, 0.0});
  EXPECT_FALSE(ComputeForceMetrics(log, DwellWindow{5000.0, 50.0, 0.5}).has_value());
}

// A workpiece force on a 1 ms grid from a function of time.
template <typename F>
SignalLog WorkpieceRecord(double duration_s, F force) {
  SignalLog log({"t_s", "external_force_n"});
  for (int k = 0; k <= static_cast<int>(std::lround(duration_s * 1e3)); ++k)
    log.Append(std::array<double, 2>{1e-3 * k, force(1e-3 * k)});
  return log;
}

// Issue 25.2: a force that passes the band on the way up, overshoots out of it and comes back
// holds from its last entry; the dwell is not counted from the first pass.
TEST(PressVerdict, HeldCountsFromTheLastEntryIntoTheBand) {
  const DwellWindow w{5000.0, 50.0, 0.5};
  // Up through the band at 0.1 s, 5400 N from 0.102 s, back to 5000 N from 0.3 s to 0.9 s.
  const SignalLog log = WorkpieceRecord(1.2, [](double t) {
    return t < 0.1 ? 5e4 * t : t < 0.2995 ? 5400.0 : t <= 0.9005 ? 5000.0 : 0.0;
  });
  const PressVerdict v = JudgePress(log, w);
  EXPECT_EQ(v.outcome, PressOutcome::kHeld);
  EXPECT_STREQ(ToString(v.outcome), "held");
  EXPECT_NEAR(v.from_s, 0.3, 1e-9);
  // The overshoot before the dwell leaves it held, and is reported as the run's peak.
  EXPECT_TRUE(v.overshot);
  EXPECT_EQ(v.peak_force_n, 5400.0);
  EXPECT_NEAR(v.peak_at_s, 0.1, 1e-9);
  EXPECT_EQ(v.worst_error_n, 0.0);  // exactly 5000 N over the held dwell
  // The same force held 0.4 s only: not held, with the overshoot as its worst excursion.
  const SignalLog short_hold = WorkpieceRecord(1.2, [](double t) {
    return t < 0.1 ? 5e4 * t : t < 0.2995 ? 5400.0 : t <= 0.7005 ? 5000.0 : 0.0;
  });
  const PressVerdict n = JudgePress(short_hold, w);
  EXPECT_EQ(n.outcome, PressOutcome::kNotHeld);
  EXPECT_NEAR(n.from_s, 0.099, 1e-9);  // 4950 N at 0.099 s
  EXPECT_NEAR(n.worst_error_n, 400.0, 1e-9);
  EXPECT_NEAR(n.worst_error_at_s, 0.1, 1e-9);
  EXPECT_NEAR(n.longest_in_band_s, 0.4, 1e-9);
  EXPECT_NE(n.reason.find("400.0 N off at 0.100 s"), std::string::npos) << n.reason;
}

// The press cycle times its dwell by its piston force, which reaches the band before the
// workpiece's when friction lies between them, and returns 0.5 s after that: a workpiece force in
// the band from 21 ms later to the return was held for the dwell the cycle ran (a new user's press
// with 400 N of seal friction read not_held, 0.479 s in the band of 0.5 s). Entering later than a
// tenth of the dwell, it was not.
TEST(PressVerdict, HeldForTheDwellTheCycleTimedByItsPistonForce) {
  const DwellWindow w{120000.0, 1000.0, 0.5};
  const auto record = [](double lag_s) {
    SignalLog log({"t_s", "piston_force_n", "external_force_n"});
    for (int k = 0; k <= 2000; ++k) {
      const double t = 1e-3 * k;
      // The piston force in the band from 1.0 s to the return at 1.5 s; the workpiece's lag_s late.
      const double piston = t < 1.0 ? 100000.0 : t <= 1.5 ? 120000.0 : 0.0;
      const double workpiece = t < 1.0 + lag_s ? 100000.0 : t <= 1.5 ? 120500.0 : 0.0;
      log.Append(std::array<double, 3>{t, piston, workpiece});
    }
    return log;
  };
  const PressVerdict held = JudgePress(record(0.021), w);
  EXPECT_EQ(held.outcome, PressOutcome::kHeld) << held.reason;
  EXPECT_NEAR(held.from_s, 1.021, 1e-9);
  EXPECT_NEAR(held.worst_error_n, 500.0, 1e-9);  // up to the return, not through it
  EXPECT_NE(held.reason.find("the cycle counts its dwell from its piston force"),
            std::string::npos);
  EXPECT_EQ(JudgePress(record(0.06), w).outcome, PressOutcome::kNotHeld);
}

// The piston on its end stop: the piston force may be in the band, the workpiece's is 0.
TEST(PressVerdict, NotReachedNamesTheClosestApproach) {
  const PressVerdict v =
      JudgePress(WorkpieceRecord(1.0, [](double t) { return 3000.0 * std::min(t, 0.5); }),
                 DwellWindow{5000.0, 50.0, 0.5});
  EXPECT_EQ(v.outcome, PressOutcome::kNotReached);
  EXPECT_NEAR(v.worst_error_n, 3500.0, 1e-9);
  EXPECT_NE(v.reason.find("never came within 50 N of 5000 N"), std::string::npos) << v.reason;
}

// A force that jumps across the whole band between two output instants reached the setpoint:
// it is not "not reached" (a bulk modulus typed in bar drove 20 kN to 23.9 kN in one step).
TEST(PressVerdict, AJumpAcrossTheBandBetweenInstantsIsReached) {
  const PressVerdict v =
      JudgePress(WorkpieceRecord(1.0, [](double t) { return t < 0.4995 ? 4000.0 : 6000.0; }),
                 DwellWindow{5000.0, 50.0, 0.2});
  EXPECT_EQ(v.outcome, PressOutcome::kNotHeld);
  EXPECT_NEAR(v.from_s, 0.5, 1e-9);
  EXPECT_EQ(v.worst_error_n, 1000.0);
}

// A stretch that spans dwell_s to within the grid's rounding holds: 0.49975 + 0.00025 < 0.5.
TEST(PressVerdict, TheDwellsLengthIsComparedWithoutRoundingOnTheGrid) {
  SignalLog log({"t_s", "external_force_n"});
  for (int k = 0; k <= 4000; ++k) {
    const double t = 2.5e-4 * k;
    log.Append(std::array<double, 2>{t, t >= 0.25 && t <= 0.74975 + 1e-12 ? 5000.0 : 0.0});
  }
  EXPECT_EQ(JudgePress(log, DwellWindow{5000.0, 50.0, 0.5}).outcome, PressOutcome::kHeld);
}

TEST(PressVerdict, ARunEndingInsideTheDwellIsNotHeldAndSaysSo) {
  const PressVerdict v =
      JudgePress(WorkpieceRecord(0.8, [](double t) { return t < 0.4995 ? 0.0 : 5000.0; }),
                 DwellWindow{5000.0, 50.0, 0.5});
  EXPECT_EQ(v.outcome, PressOutcome::kNotHeld);
  EXPECT_NE(v.reason.find("the run ended 0.300 s into the dwell"), std::string::npos) << v.reason;
  // The whole dwell inside the run, to the last instant: held.
  EXPECT_EQ(JudgePress(WorkpieceRecord(1.0, [](double t) { return t < 0.4995 ? 0.0 : 5000.0; }),
                       DwellWindow{5000.0, 50.0, 0.5})
                .outcome,
            PressOutcome::kHeld);
}

TEST(PressVerdict, ForceMetricsCarryTheVerdictOfTheRampPastTheBand) {
  // PressRecord's force passes the band and settles 80 N above the setpoint: not held.
  const auto m = ComputeForceMetrics(PressRecord(), DwellWindow{5000.0, 50.0, 0.5});
  ASSERT_TRUE(m.has_value() && m->press.has_value());
  EXPECT_EQ(m->press->outcome, PressOutcome::kNotHeld);
  EXPECT_NEAR(m->press->worst_error_n, 80.0, 1e-9);
}

// Held one output step short of the dwell (the band's edges fall between instants): its worst
// error is the stretch's, not the row after it, outside the band (a made-up press read "held ...
// within 400 N ... at most 747.8 N off").
TEST(PressVerdict, HeldOneStepShortReadsItsWorstErrorInsideTheStretch) {
  const DwellWindow w{5000.0, 50.0, 0.5};
  const SignalLog log = WorkpieceRecord(1.2, [](double t) {
    return t < 0.0995 ? 0.0 : t < 0.5995 ? 5000.0 + 20.0 * std::sin(40.0 * t) : 6000.0;
  });
  const PressVerdict v = JudgePress(log, w);
  ASSERT_EQ(v.outcome, PressOutcome::kHeld) << v.reason;
  EXPECT_LE(v.worst_error_n, 20.0);  // the sine's amplitude, not the 1000 N after the stretch
  EXPECT_GT(v.worst_error_n, 19.0);
}

// A tool's weight of 1177 N pressing with the piston (a constant term of -1177 N) beside a
// workpiece: the piston holds press_force_n against their sum, so the part sees press_force_n
// plus the weight. Its target is press_force_n less the other terms: held. Judged against
// press_force_n itself no setpoint could hold it (a new user's 20 kN press read not_held, 1183 N
// off). The same record with a setpoint the part never reaches is not_reached, naming the target.
TEST(PressVerdict, ThePartsTargetIsTheSetpointLessTheOtherForces) {
  ExternalForce weight;
  weight.kind = ExternalForceKind::kConstant;
  weight.force_n = -1177.0;
  ExternalForce part;
  part.kind = ExternalForceKind::kWorkpiece;
  part.workpiece_position_m = 0.05;
  part.workpiece_stiffness_n_per_m = 2e7;
  // The piston presses to a depth where the sum of the terms is 18823 N: the part at 20000 N.
  const double depth_m = 20000.0 / part.workpiece_stiffness_n_per_m;
  SignalLog log({"t_s", "position_m", "velocity_m_s", "external_force_n"});
  for (int k = 0; k <= 1000; ++k) {
    const double t = 1e-3 * k;
    const double x = part.workpiece_position_m + depth_m * std::min(t / 0.2, 1.0);
    const double sum = weight.Force(t, x, 0.0) + part.Force(t, x, 0.0);
    log.Append(std::array<double, 4>{t, x, 0.0, sum});
  }
  DwellWindow w{18823.0, 200.0, 0.5, {part}};
  const PressVerdict v = JudgePress(log, w);
  EXPECT_EQ(v.outcome, PressOutcome::kHeld) << v.reason;
  EXPECT_NEAR(v.peak_force_n, 20000.0, 1e-6);  // the part's own force, not the sum
  EXPECT_FALSE(v.overshot);
  // The ramp rises 100 N a row: its first row in the 200 N band is 100 N short, then none is off.
  EXPECT_NEAR(v.worst_error_n, 100.0, 1e-6);
  EXPECT_NE(v.reason.find("of 20000.0 N (press_force_n 18823 N less the other external forces)"),
            std::string::npos)
      << v.reason;
  w.force_n = 25000.0;
  const PressVerdict n = JudgePress(log, w);
  EXPECT_EQ(n.outcome, PressOutcome::kNotReached);
  EXPECT_NEAR(n.worst_error_n, 25000.0 - 18823.0, 1e-6);  // the sum against the setpoint
  EXPECT_NE(n.reason.find("of 26177.0 N (press_force_n 25000 N"), std::string::npos) << n.reason;
}

}  // namespace
}  // namespace hydroservo
