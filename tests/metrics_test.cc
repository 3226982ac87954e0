// The metrics on signals whose answer is known: the damping fit on synthetic
// decays of known zeta (with noise, offset, drift and quantization), and the
// verdicts on settled, swinging, growing, decaying and cut-short signals.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "metrics/damping.h"
#include "metrics/verdict.h"

namespace crane::metrics {
namespace {

struct Signal {
  std::vector<double> t, y;
};

// A damped mode of natural frequency wn [rad/s] and ratio zeta, released at t0 from an
// impulse (y starts at the offset with a velocity), sampled at 100 Hz for `span` s after a
// second of rest; plus offset, drift [m/s], white noise (sd) and quantization (step).
Signal Decay(double zeta, double wn, double amplitude, double span, double noise, double step, unsigned seed,
             double drift = 1e-4) {
  Signal s;
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  const double wd = wn * std::sqrt(1.0 - zeta * zeta), sigma = zeta * wn, t0 = 1.0;
  for (int k = 0; k <= static_cast<int>((t0 + span) * 100); ++k) {
    const double t = k * 0.01, tau = t - t0;
    double y = 2.5 + drift * t;
    if (tau >= 0) y += amplitude * std::exp(-sigma * tau) * std::sin(wd * tau);
    y += noise * n(rng);
    if (step > 0) y = step * std::round(y / step);
    s.t.push_back(t);
    s.y.push_back(y);
  }
  return s;
}

TEST(DampingFit, RecoversZetaFromTwoPercentToEightyWithNoiseOffsetDriftAndQuantization) {
  // 20 mm at 2.5 m, noise 40 um (0.2% of the amplitude, four times the tracker's), 10 um steps.
  double worst = 0.0;
  for (double wn : {3.0, 7.0}) {
    for (double zeta : {0.02, 0.05, 0.1, 0.2, 0.3, 0.5, 0.65, 0.8}) {
      for (unsigned seed : {1u, 2u, 3u}) {
        const Signal s = Decay(zeta, wn, 0.02, 15.0, 4e-5, 1e-5, seed);
        const DampingFit f = FitDampedMode(s.t, s.y, 1.0);
        ASSERT_TRUE(f.determined()) << "zeta " << zeta << " wn " << wn << ": " << f.reason;
        const double err = std::abs(f.damping_ratio - zeta) / zeta;
        worst = std::max(worst, err);
        EXPECT_LE(err, 0.05) << "zeta " << zeta << " wn " << wn << " seed " << seed << ": " << f.damping_ratio;
        EXPECT_NEAR(f.omega_d, wn * std::sqrt(1 - zeta * zeta), 0.05 * wn) << zeta;
      }
    }
  }
  RecordProperty("worst_relative_error", std::to_string(worst));
  std::printf("[ figures  ] 48 decays, zeta 0.02-0.8 at 3 and 7 rad/s: worst error %.2f%% of zeta\n", 100.0 * worst);
}

TEST(DampingFit, ZetaIsTheSameWhereverTheFitStartsInTheDecay) {
  // A fit from a later start sees a smaller, still damped mode: the same zeta.
  const Signal s = Decay(0.1, 7.0, 0.02, 15.0, 4e-5, 1e-5, 4);
  for (double from : {1.0, 1.7, 2.3}) {
    const DampingFit f = FitDampedMode(s.t, s.y, from);
    ASSERT_TRUE(f.determined()) << f.reason;
    EXPECT_NEAR(f.damping_ratio, 0.1, 0.005) << from;
  }
}

TEST(DampingFit, IsNullWhereTheSignalCannotDetermineIt) {
  // Noise alone.
  Signal noise = Decay(0.1, 7.0, 0.0, 15.0, 4e-5, 0.0, 5, 0.0);
  DampingFit f = FitDampedMode(noise.t, noise.y, 1.0);
  EXPECT_FALSE(f.determined());
  EXPECT_FALSE(f.reason.empty());
  // A decay buried in noise ten times its size.
  const Signal buried = Decay(0.2, 7.0, 4e-4, 15.0, 4e-3, 0.0, 6);
  f = FitDampedMode(buried.t, buried.y, 1.0);
  EXPECT_FALSE(f.determined()) << f.damping_ratio;
  // Overdamped: no oscillation to time.
  Signal over;
  for (int k = 0; k <= 1500; ++k) over.t.push_back(k * 0.01), over.y.push_back(0.02 * std::exp(-3.0 * k * 0.01));
  f = FitDampedMode(over.t, over.y, 0.0);
  EXPECT_FALSE(f.determined()) << f.damping_ratio;
  // A window too short for half a cycle of a slow mode.
  const Signal slow = Decay(0.05, 0.5, 0.02, 2.0, 4e-5, 0.0, 7);
  f = FitDampedMode(slow.t, slow.y, 1.0);
  EXPECT_FALSE(f.determined()) << f.damping_ratio;
  // Nothing after the start.
  f = FitDampedMode(slow.t, slow.y, 100.0);
  EXPECT_FALSE(f.determined());
  EXPECT_NE(f.reason.find("fewer than 20"), std::string::npos) << f.reason;
}

// y = offset + a sin(2 pi t / period) * growth^(t / period) from t = 0 to `end` at 100 Hz.
Signal Swing(double a, double period, double growth, double end, double noise = 0.0) {
  Signal s;
  std::mt19937 rng(9);
  std::normal_distribution<double> n(0.0, noise > 0 ? noise : 1.0);
  for (int k = 0; k <= static_cast<int>(end * 100); ++k) {
    const double t = k * 0.01;
    s.t.push_back(t);
    s.y.push_back(3.0 + a * std::sin(2 * M_PI * t / period) * std::pow(growth, t / period) + (noise > 0 ? n(rng) : 0.0));
  }
  return s;
}

RunVerdict JudgeZ(const Signal& s, double quiet_from, VerdictCriteria c = {}) {
  return Judge(s.t, {{"tip z", &s.y}}, quiet_from, c);
}

TEST(Verdict, SettledWithinTheBandOverTheLastWindow) {
  const Signal s = Swing(0.5e-3, 1.5, 1.0, 30.0, 1e-4);
  const RunVerdict v = JudgeZ(s, 10.0);
  EXPECT_EQ(v.verdict, Verdict::kSettled) << v.reason;
  EXPECT_TRUE(v.ok());
}

TEST(Verdict, ASustainedSwingIsALimitCycleWithItsAmplitudeAndPeriod) {
  // The payload-adaptation swing this verdict was made for: 0.36 m, 10 s, over 60 s of rest.
  RunVerdict v = JudgeZ(Swing(0.36, 10.0, 1.0, 80.0), 20.0);
  EXPECT_EQ(v.verdict, Verdict::kLimitCycle) << v.reason;
  EXPECT_NEAR(v.period, 10.0, 0.1);
  EXPECT_NEAR(v.amplitude, 0.36, 0.01);
  // Valve hunting: +-3 mm at 1.3 s with noise.
  v = JudgeZ(Swing(3e-3, 1.3, 1.0, 30.0, 1e-4), 10.0);
  EXPECT_EQ(v.verdict, Verdict::kLimitCycle) << v.reason;
  EXPECT_NEAR(v.period, 1.3, 0.05);
  EXPECT_FALSE(v.ok());
}

TEST(Verdict, AGrowingSwingDiverges) {
  const RunVerdict v = JudgeZ(Swing(2e-3, 2.0, 1.5, 30.0), 5.0);
  EXPECT_EQ(v.verdict, Verdict::kDiverged) << v.reason;
}

TEST(Verdict, ADecayStillAboveTheBandAtTheEndIsNotSettled) {
  // A lightly damped mode (zeta 0.02: x0.88 per period) still ringing at the end.
  RunVerdict v = JudgeZ(Swing(0.05, 1.0, 0.88, 20.0), 2.0);
  EXPECT_EQ(v.verdict, Verdict::kNotSettled) << v.reason;
  // A drift.
  Signal drift;
  for (int k = 0; k <= 3000; ++k) drift.t.push_back(k * 0.01), drift.y.push_back(1e-3 * k * 0.01);
  v = JudgeZ(drift, 5.0);
  EXPECT_EQ(v.verdict, Verdict::kNotSettled) << v.reason;
}

TEST(Verdict, ARunShorterThanItsWindowAfterItsLastEventIsNotSettled) {
  const Signal s = Swing(0.0, 1.0, 1.0, 10.0);  // perfectly still, but judged too early
  const RunVerdict v = JudgeZ(s, 7.0);
  EXPECT_EQ(v.verdict, Verdict::kNotSettled) << v.reason;
  EXPECT_NE(v.reason.find("less than the 5.00 s window"), std::string::npos) << v.reason;
}

TEST(Verdict, TheWorstSignalDecidesAndTheBandIsAKey) {
  const Signal still = Swing(0.0, 1.0, 1.0, 30.0), swing = Swing(3e-3, 1.3, 1.0, 30.0);
  RunVerdict v = Judge(still.t, {{"tip z", &still.y}, {"tip x", &swing.y}}, 10.0, {});
  EXPECT_EQ(v.verdict, Verdict::kLimitCycle);
  EXPECT_NE(v.reason.find("tip x"), std::string::npos) << v.reason;
  VerdictCriteria wide;
  wide.band = 5e-3;
  v = Judge(still.t, {{"tip z", &still.y}, {"tip x", &swing.y}}, 10.0, wide);
  EXPECT_EQ(v.verdict, Verdict::kSettled) << v.reason;
}

TEST(Verdict, NamesRoundTrip) {
  for (Verdict v : {Verdict::kSettled, Verdict::kLimitCycle, Verdict::kDiverged, Verdict::kNotSettled, Verdict::kFaulted}) {
    Verdict back;
    ASSERT_TRUE(ParseVerdict(VerdictName(v), back));
    EXPECT_EQ(back, v);
  }
  Verdict x;
  EXPECT_FALSE(ParseVerdict("ok", x));
}

}  // namespace
}  // namespace crane::metrics
