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

// aperiodic: the fit says "no oscillation to time" only of a decay it explains faster than any
// oscillation; not of noise, of a mode buried in noise, or of a slow mode cut short.
TEST(DampingFit, AnAperiodicDecayIsToldFromOneTheDataCannotTime) {
  for (double zeta : {1.0, 1.5, 3.0}) {  // critically and over-damped, wn 3 rad/s, with noise
    Signal over;
    std::mt19937 rng(3);
    std::normal_distribution<double> n(0.0, 1.0);
    const double wn = 3.0;
    for (int k = 0; k <= 1500; ++k) {
      const double t = k * 0.01;
      double y;
      if (zeta == 1.0) {
        y = 0.02 * t * std::exp(-wn * t);
      } else {
        const double r = wn * std::sqrt(zeta * zeta - 1.0);
        y = 0.02 * (std::exp((-zeta * wn + r) * t) - std::exp((-zeta * wn - r) * t));
      }
      over.t.push_back(t);
      over.y.push_back(1.0 + y + 4e-6 * n(rng));
    }
    const DampingFit f = FitDampedMode(over.t, over.y, 0.0);
    EXPECT_FALSE(f.determined()) << zeta << ": " << f.damping_ratio;
    EXPECT_TRUE(f.aperiodic) << zeta << ": " << f.reason;
  }
  const Signal noise = Decay(0.1, 7.0, 0.0, 15.0, 4e-5, 0.0, 5, 0.0);
  EXPECT_FALSE(FitDampedMode(noise.t, noise.y, 1.0).aperiodic);
  const Signal buried = Decay(0.2, 7.0, 4e-4, 15.0, 4e-3, 0.0, 6);
  EXPECT_FALSE(FitDampedMode(buried.t, buried.y, 1.0).aperiodic);
  const Signal slow = Decay(0.05, 0.5, 0.02, 2.0, 4e-5, 0.0, 7);
  const DampingFit f = FitDampedMode(slow.t, slow.y, 1.0);
  EXPECT_FALSE(f.aperiodic) << f.reason;
  const Signal light = Decay(0.3, 3.0, 0.01, 15.0, 4e-5, 1e-6, 8);
  const DampingFit g = FitDampedMode(light.t, light.y, 1.0);
  EXPECT_TRUE(g.determined());
  EXPECT_FALSE(g.aperiodic);
}

TEST(DampingFit, ADecayRateRunToZeroIsNotDetermined) {
  // 4 mm of noise on a 20 mm mode of zeta 0.01 over 5 s: the fit's decay rate runs to 0 (ln sigma
  // to -inf), where zeta's sd, taken as zeta times that of ln zeta, is no longer 0 +- 0.
  const Signal s = Decay(0.01, 1.5, 0.02, 5.0, 4e-3, 1e-5, 1);
  const DampingFit f = FitDampedMode(s.t, s.y, 1.0);
  EXPECT_FALSE(f.determined()) << f.damping_ratio << " +- " << f.zeta_uncertainty;
  EXPECT_FALSE(f.reason.empty());
}

// A released mode of the response: y += amplitude e^{-zeta wn tau} sin(wd tau + phase).
struct ModeSpec {
  double zeta, wn, amplitude, phase;
};

// The sum of the modes after a second of rest, sampled at 100 Hz for `span` s, on 2.5 m with
// a 1e-4 m/s drift; white noise (sd) and quantization (step).
Signal Modes(const std::vector<ModeSpec>& modes, double span, double noise, double step, unsigned seed) {
  Signal s;
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  const double t0 = 1.0;
  for (int k = 0; k <= static_cast<int>((t0 + span) * 100); ++k) {
    const double t = k * 0.01, tau = t - t0;
    double y = 2.5 + 1e-4 * t;
    for (const ModeSpec& m : modes) {
      if (tau >= 0)
        y += m.amplitude * std::exp(-m.zeta * m.wn * tau) *
             std::sin(m.wn * std::sqrt(1 - m.zeta * m.zeta) * tau + m.phase);
    }
    y = step * std::round((y + noise * n(rng)) / step);
    s.t.push_back(t);
    s.y.push_back(y);
  }
  return s;
}

double Wd(double zeta, double wn) { return wn * std::sqrt(1 - zeta * zeta); }

TEST(DampingFit, ASingleModeGetsNoSecondModeAndTheOneModeFitIsUnchanged) {
  // The synthetic grid above: the second mode's search finds only noise, and the result is
  // exactly the one-mode fit's.
  DampingFitOptions one;
  one.max_modes = 1;
  for (double wn : {3.0, 7.0}) {
    for (double zeta : {0.02, 0.05, 0.1, 0.2, 0.3, 0.5, 0.65, 0.8}) {
      for (unsigned seed : {1u, 2u, 3u}) {
        const Signal s = Decay(zeta, wn, 0.02, 15.0, 4e-5, 1e-5, seed);
        const DampingFit f = FitDampedMode(s.t, s.y, 1.0), f1 = FitDampedMode(s.t, s.y, 1.0, one);
        EXPECT_FALSE(f.has_second) << "zeta " << zeta << " wn " << wn << " seed " << seed << ": a second mode zeta "
                                   << f.second.damping_ratio << " at " << f.second.omega_d << " rad/s, amplitude "
                                   << f.second.amplitude;
        EXPECT_FALSE(f.second_reason.empty());
        EXPECT_FALSE(std::isfinite(f.second.damping_ratio));
        EXPECT_EQ(f.damping_ratio, f1.damping_ratio) << zeta;
        EXPECT_EQ(f.omega_d, f1.omega_d) << zeta;
        EXPECT_EQ(f.explained, f1.explained) << zeta;
        EXPECT_FALSE(f1.has_second);
      }
    }
  }
}

TEST(DampingFit, RecoversBothModesOfADominantDecayWithALightRinging) {
  // 10 mm at 3 rad/s, zeta 0.55, with 0.5-2 mm of ringing at 7 rad/s, zeta 0.02-0.05; 40 um
  // noise, 1 um steps, 20 s. One mode alone reads the dominant zeta 2-5% low or not at all.
  double worst1 = 0.0, worst2 = 0.0, worst_w = 0.0;
  for (double zeta2 : {0.02, 0.03, 0.05}) {
    for (double a2 : {0.5e-3, 1e-3, 2e-3}) {
      for (unsigned seed : {1u, 2u, 3u}) {
        const Signal s = Modes({{0.55, 3.0, 0.01, 0.0}, {zeta2, 7.0, a2, 1.0}}, 20.0, 4e-5, 1e-6, seed);
        const DampingFit f = FitDampedMode(s.t, s.y, 1.0);
        ASSERT_TRUE(f.determined()) << f.reason;
        ASSERT_TRUE(f.has_second) << "zeta2 " << zeta2 << " a2 " << a2 << " seed " << seed << ": " << f.second_reason;
        const double e1 = std::abs(f.damping_ratio - 0.55) / 0.55,
                     e2 = std::abs(f.second.damping_ratio - zeta2) / zeta2;
        const double ew =
            std::max(std::abs(f.omega_d / Wd(0.55, 3.0) - 1), std::abs(f.second.omega_d / Wd(zeta2, 7.0) - 1));
        worst1 = std::max(worst1, e1), worst2 = std::max(worst2, e2), worst_w = std::max(worst_w, ew);
        EXPECT_LE(e1, 0.05) << "zeta2 " << zeta2 << " a2 " << a2 << " seed " << seed << ": " << f.damping_ratio;
        EXPECT_LE(e2, 0.05) << "zeta2 " << zeta2 << " a2 " << a2 << " seed " << seed << ": " << f.second.damping_ratio;
        EXPECT_LE(ew, 0.01) << "zeta2 " << zeta2 << " a2 " << a2 << " seed " << seed << ": " << f.omega_d << ", "
                            << f.second.omega_d;
        EXPECT_NEAR(f.second.amplitude, a2, 0.05 * a2);
        EXPECT_TRUE(f.second_reason.empty()) << f.second_reason;
        EXPECT_LE(f.second.zeta_uncertainty, 0.1 * f.second.damping_ratio);
      }
    }
  }
  // A slower ringing too: 10 mm at 7 rad/s, zeta 0.3, with 1 mm at 2 rad/s.
  for (double zeta2 : {0.02, 0.05}) {
    const Signal s = Modes({{0.3, 7.0, 0.01, 0.0}, {zeta2, 2.0, 1e-3, 1.0}}, 20.0, 4e-5, 1e-6, 4);
    const DampingFit f = FitDampedMode(s.t, s.y, 1.0);
    ASSERT_TRUE(f.has_second) << f.second_reason;
    const double e1 = std::abs(f.damping_ratio - 0.3) / 0.3, e2 = std::abs(f.second.damping_ratio - zeta2) / zeta2;
    const double ew = std::max(std::abs(f.omega_d / Wd(0.3, 7.0) - 1), std::abs(f.second.omega_d / Wd(zeta2, 2.0) - 1));
    worst1 = std::max(worst1, e1), worst2 = std::max(worst2, e2), worst_w = std::max(worst_w, ew);
    EXPECT_LE(e1, 0.05) << f.damping_ratio;
    EXPECT_LE(e2, 0.05) << f.second.damping_ratio;
    EXPECT_LE(ew, 0.01) << f.omega_d << ", " << f.second.omega_d;
  }
  std::printf("[ figures  ] 29 two-mode responses: worst error %.2f%% of the dominant zeta, %.2f%% of the second's, "
              "%.2f%% of omega_d\n", 100.0 * worst1, 100.0 * worst2, 100.0 * worst_w);
}

TEST(DampingFit, ASecondModeTooSmallToDetermineIsNotReported) {
  // Ringing of half and of one noise sd (40 um): the first does not pay for its parameters,
  // the second does but its zeta is not determined to 10%. The dominant mode stands alone.
  for (double a2 : {20e-6, 40e-6}) {
    for (unsigned seed : {1u, 2u, 3u}) {
      const Signal s = Modes({{0.55, 3.0, 0.01, 0.0}, {0.03, 7.0, a2, 1.0}}, 20.0, 4e-5, 1e-6, seed);
      const DampingFit f = FitDampedMode(s.t, s.y, 1.0);
      EXPECT_FALSE(f.has_second) << "a2 " << a2 << " seed " << seed << ": zeta " << f.second.damping_ratio;
      EXPECT_FALSE(f.second_reason.empty());
      ASSERT_TRUE(f.determined()) << f.reason;
      EXPECT_NEAR(f.damping_ratio, 0.55, 0.05 * 0.55);
    }
  }
}

TEST(DampingFit, TheDominantModeIsTheOneOfLargerAmplitude) {
  // A light ringing of the larger amplitude is the dominant mode; a heavy decay of the larger
  // amplitude is, even when the light one (more energy) is the one a single mode finds.
  struct Case {
    ModeSpec big, small;
  };
  for (const Case& c : {Case{{0.03, 7.0, 0.01, 1.0}, {0.55, 3.0, 0.003, 0.0}},
                        Case{{0.55, 3.0, 0.006, 0.0}, {0.03, 7.0, 0.004, 1.0}}}) {
    const Signal s = Modes({c.big, c.small}, 20.0, 4e-5, 1e-6, 1);
    const DampingFit f = FitDampedMode(s.t, s.y, 1.0);
    ASSERT_TRUE(f.has_second) << f.second_reason;
    EXPECT_GT(f.amplitude, f.second.amplitude);
    EXPECT_NEAR(f.damping_ratio, c.big.zeta, 0.05 * c.big.zeta);
    EXPECT_NEAR(f.omega_d, Wd(c.big.zeta, c.big.wn), 0.01 * c.big.wn);
    EXPECT_NEAR(f.second.damping_ratio, c.small.zeta, 0.05 * c.small.zeta);
    EXPECT_NEAR(f.second.omega_d, Wd(c.small.zeta, c.small.wn), 0.01 * c.small.wn);
    EXPECT_NEAR(f.amplitude, c.big.amplitude, 0.05 * c.big.amplitude);
  }
}

TEST(DampingFit, MaxModesOneFitsOneMode) {
  const Signal s = Modes({{0.55, 3.0, 0.01, 0.0}, {0.03, 7.0, 1e-3, 1.0}}, 20.0, 4e-5, 1e-6, 1);
  DampingFitOptions one;
  one.max_modes = 1;
  const DampingFit f = FitDampedMode(s.t, s.y, 1.0, one);
  EXPECT_FALSE(f.has_second);
  EXPECT_EQ(f.second_reason, "max_modes is 1");
}

// y = offset + a sin(2 pi t / period) * growth^(t / period) from t = 0 to `end` at 100 Hz.
Signal Swing(double a, double period, double growth, double end, double noise = 0.0) {
  Signal s;
  std::mt19937 rng(9);
  std::normal_distribution<double> n(0.0, noise > 0 ? noise : 1.0);
  for (int k = 0; k <= static_cast<int>(end * 100); ++k) {
    const double t = k * 0.01;
    s.t.push_back(t);
    s.y.push_back(3.0 + a * std::sin(2 * M_PI * t / period) * std::pow(growth, t / period) +
                  (noise > 0 ? n(rng) : 0.0));
  }
  return s;
}

// A scenario's defaults (scenario::VerdictSpec): a 2 mm band over the last 5 s.
constexpr VerdictCriteria kDefaults{2e-3, 5.0};

RunVerdict JudgeZ(const Signal& s, double quiet_from, VerdictCriteria c = kDefaults) {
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
  RunVerdict v = Judge(still.t, {{"tip z", &still.y}, {"tip x", &swing.y}}, 10.0, kDefaults);
  EXPECT_EQ(v.verdict, Verdict::kLimitCycle);
  EXPECT_NE(v.reason.find("tip x"), std::string::npos) << v.reason;
  VerdictCriteria wide = kDefaults;
  wide.band = 5e-3;
  v = Judge(still.t, {{"tip z", &still.y}, {"tip x", &swing.y}}, 10.0, wide);
  EXPECT_EQ(v.verdict, Verdict::kSettled) << v.reason;
}

TEST(Verdict, NamesRoundTrip) {
  for (Verdict v :
       {Verdict::kSettled, Verdict::kLimitCycle, Verdict::kDiverged, Verdict::kNotSettled, Verdict::kFaulted}) {
    Verdict back;
    ASSERT_TRUE(ParseVerdict(VerdictName(v), back));
    EXPECT_EQ(back, v);
  }
  Verdict x;
  EXPECT_FALSE(ParseVerdict("ok", x));
}

}  // namespace
}  // namespace crane::metrics
