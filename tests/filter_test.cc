// The controller's filters against hand-computed cases (no MuJoCo): eq. 55-62's bandpass
// and the tip frequency's identification.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <random>

#include "controller/deflection_controller.h"
#include "controller/filter/bandpass.h"
#include "controller/filter/frequency_identifier.h"
#include "controller/filter/tip_frequency.h"

namespace crane::controller {
namespace {

TEST(Bandpass, MatchesItsZTransferFunction) {
  const double ts = 0.01, w = 7.6, a = 1.0 / (1.0 + w * ts);
  AdaptiveBandpass f(ts);
  double x1 = 0, y1 = 0, y2 = 0;
  std::srand(3);
  for (int k = 0; k < 3000; ++k) {
    const double x = 100.0 + 10.0 * std::sin(0.05 * k) + (std::rand() % 1000) * 1e-3;
    if (k == 0) x1 = x;  // primed: no step from zero
    const double y = 2.0 * a * y1 - a * a * y2 + 2.0 * (1.0 - a) * a * (x - x1);
    EXPECT_NEAR(f.Step(x, w), y, 1e-9) << k;
    y2 = y1, y1 = y, x1 = x;
  }
}

// Measured gain and phase of the digital filter against eq. 55.
std::complex<double> MeasuredResponse(double w_f, double w) {
  AdaptiveBandpass f(0.01);
  double ss = 0, sc = 0;
  const int settle = 20000, n = 40000;
  for (int k = 0; k < settle + n; ++k) {
    const double t = k * 0.01, y = f.Step(std::sin(w * t), w_f);
    if (k >= settle) ss += y * std::sin(w * t), sc += y * std::cos(w * t);
  }
  return {2.0 * ss / n, 2.0 * sc / n};  // y = Re * sin + Im * cos: gain |.|, phase arg
}

TEST(Bandpass, FollowsTheAnalyticBandpassOfEq55) {
  const double w_f = 7.6;
  const auto c = MeasuredResponse(w_f, w_f);
  EXPECT_NEAR(std::abs(c), 1.0, 0.05);
  EXPECT_NEAR(std::arg(c) * 180.0 / M_PI, 0.0, 2.0);
  for (double r : {0.5, 2.0}) {
    const auto m = MeasuredResponse(w_f, r * w_f);
    EXPECT_NEAR(std::abs(m), 2 * r / (1 + r * r), 0.1 * 0.8) << r;
  }
  // paper-checks.md: 0.963 at the centre, 0.788 at half, 0.755 at twice.
  EXPECT_NEAR(std::abs(c), 0.963, 0.002);
  EXPECT_NEAR(std::abs(MeasuredResponse(w_f, 0.5 * w_f)), 0.788, 0.002);
  EXPECT_NEAR(std::abs(MeasuredResponse(w_f, 2.0 * w_f)), 0.755, 0.002);
}

TEST(Bandpass, CentreFollowsTheTelescopeWithoutAStep) {
  // A constant load pressure gives no output while x_t, and so omega_f, moves.
  AdaptiveBandpass f(0.01);
  for (int k = 0; k < 2000; ++k) {
    const double xt = 4.168 - 2.153 * std::min(1.0, k / 1500.0);
    EXPECT_EQ(f.Step(123.4, EstimatedTipFrequency(xt)), 0.0) << k;
  }
  // With an oscillating input, a jump in omega_f does not jump the output.
  AdaptiveBandpass g(0.01);
  double prev = 0, biggest = 0, at_jump = 0;
  for (int k = 0; k < 2000; ++k) {
    const double w = k < 1000 ? EstimatedTipFrequency(4.168) : EstimatedTipFrequency(2.015);
    const double y = g.Step(120.0 + 5.0 * std::sin(6.5 * k * 0.01), w);
    if (k > 500 && k < 1000) biggest = std::max(biggest, std::abs(y - prev));
    if (k == 1000) at_jump = std::abs(y - prev);
    prev = y;
  }
  EXPECT_LT(at_jump, 1.2 * biggest);
}

// Frequency identification (not in the paper): synthetic load pressures at 100 Hz, eq. 54's
// value at Figure 15's pose as the prior.
constexpr double kPrior = EstimatedTipFrequency(3.288);  // 7.18 rad/s

TEST(FrequencyIdentifier, FindsADampedRingingsFrequencyThroughNoiseAndOffset) {
  // The static load pressure (120 bar), a load impulse's ringing at 1 s
  // (20 bar, damping ratio 0.05), white transducer noise of 0.5 bar.
  for (double omega : {6.3, 8.0}) {
    ASSERT_GT(std::abs(omega - kPrior), 0.1 * omega) << "eq. 54 must be far off for the test to mean anything";
    const double zeta = 0.05, omega_d = omega * std::sqrt(1 - zeta * zeta);
    FrequencyIdentifier id(0.01);
    std::mt19937 rng(7);
    std::normal_distribution<double> noise(0.0, 0.5);
    double w = 0;
    for (int k = 0; k < 1500; ++k) {
      const double t = k * 0.01, r = t - 1.0;
      const double ring = r > 0 ? 20.0 * std::exp(-zeta * omega * r) * std::sin(omega_d * r) : 0.0;
      w = id.Step(120.0 + ring + noise(rng), kPrior);
      if (t < 1.0) {
        ASSERT_EQ(w, kPrior) << t;  // before the impulse: eq. 54 exactly
      }
    }
    EXPECT_GE(id.updates(), 4) << omega;
    EXPECT_NEAR(w, omega_d, 0.015 * omega_d) << omega;
    EXPECT_NEAR(id.last_measured(), omega_d, 0.015 * omega_d) << omega;
  }
}

TEST(FrequencyIdentifier, TracksAChangingFrequency) {
  // A sustained oscillation of 4 bar whose frequency steps from 6.5 to 7.8 rad/s at 30 s,
  // with noise and a slowly drifting static pressure (the crane moving).
  FrequencyIdentifier id(0.01);
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, 0.5);
  double phase = 0, w = 0, at_30 = 0;
  for (int k = 0; k < 6000; ++k) {
    const double t = k * 0.01, omega = t < 30.0 ? 6.5 : 7.8;
    phase += omega * 0.01;
    w = id.Step(100.0 + 0.5 * t + 4.0 * std::sin(phase) + noise(rng), kPrior);
    if (k == 2999) at_30 = w;
  }
  EXPECT_NEAR(at_30, 6.5, 0.01 * 6.5);
  EXPECT_NEAR(w, 7.8, 0.01 * 7.8);
}

TEST(FrequencyIdentifier, HoldsEquation54WithoutExcitation) {
  // Noise and a drifting static pressure, x_t moving (the prior with it): eq. 54, exactly.
  FrequencyIdentifier id(0.01);
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 0.5);
  for (int k = 0; k < 6000; ++k) {
    const double t = k * 0.01, prior = EstimatedTipFrequency(4.168 - 2.153 * std::min(1.0, t / 40.0));
    ASSERT_EQ(id.Step(130.0 - 20.0 * std::min(1.0, t / 40.0) + noise(rng), prior), prior) << t;
  }
  EXPECT_EQ(id.updates(), 0);
  EXPECT_EQ(id.ratio(), 1.0);

  // A strong oscillation outside the plausible range (a rope swing at 3 rad/s, 15 bar): held too.
  FrequencyIdentifier swing(0.01);
  for (int k = 0; k < 6000; ++k) {
    ASSERT_EQ(swing.Step(120.0 + 15.0 * std::sin(3.0 * k * 0.01) + noise(rng), kPrior), kPrior) << k;
  }
  EXPECT_EQ(swing.updates(), 0);

  // Isolated pulses (valve steps, a hard stop) ring the resonator at its own frequency, decaying
  // faster than a mode; they must not pull the estimate.
  FrequencyIdentifier pulses(0.01);
  for (int k = 0; k < 6000; ++k) {
    const bool pulse = k % 1000 >= 500 && k % 1000 < 510;
    ASSERT_EQ(pulses.Step(120.0 + (pulse ? 80.0 : 0.0) + noise(rng), kPrior), kPrior) << k;
  }
  EXPECT_EQ(pulses.updates(), 0);
}

TEST(FrequencyIdentifier, StaysWithinItsBounds) {
  // Oscillations just inside the plausible range [0.7, 1.4] x eq. 54 are followed there; one
  // outside it (1.6 x) is not this mode: the estimate holds at eq. 54.
  for (double ratio : {1.35, 0.75, 1.6}) {
    FrequencyIdentifier id(0.01);
    double w = 0;
    for (int k = 0; k < 6000; ++k) {
      w = id.Step(120.0 + 10.0 * std::sin(ratio * kPrior * k * 0.01), kPrior);
      ASSERT_GE(w, 0.7 * kPrior);
      ASSERT_LE(w, 1.4 * kPrior);
    }
    EXPECT_NEAR(w / kPrior, ratio > 1.4 ? 1.0 : ratio, 0.01) << ratio;
  }
}

TEST(FrequencyIdentifier, ControllerUsesEquation54UntilItIdentifiesAndAfterReset) {
  ControllerConfig cfg;
  cfg.position_control = false;
  cfg.dynamic_compensation = true;
  ControllerConfig ident = cfg;
  ident.frequency_identification = true;
  const auto& g = controller::NominalGeometry();
  DeflectionController a(cfg, g, nullptr), b(ident, g, nullptr);
  CraneState s;
  s.position = {0.395, 0.6151, 3.288};
  s.p_b = {10e5, 10e5, 10e5};
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.3e5);
  for (int pass = 0; pass < 2; ++pass) {
    // Quiet: the two controllers command the same, bit for bit.
    for (int k = 0; k < 500; ++k) {
      s.time = k * 0.01;
      s.p_a = {130e5 + noise(rng), 116e5, 1e5};
      const auto& oa = a.Step(s);
      const auto& ob = b.Step(s);
      ASSERT_EQ(oa.omega_f, kPrior);
      ASSERT_EQ(ob.omega_f, kPrior);
      ASSERT_EQ(oa.command.u[0], ob.command.u[0]) << k;
    }
    // Ringing at 6.3 rad/s: only the identifying controller moves its centre there.
    for (int k = 500; k < 2000; ++k) {
      s.time = k * 0.01;
      s.p_a[0] = 130e5 + 10e5 * std::sin(6.3 * (s.time - 5.0)) + noise(rng);
      a.Step(s);
      b.Step(s);
    }
    EXPECT_EQ(a.Step(s).omega_f, kPrior);
    EXPECT_NEAR(b.Step(s).omega_f, 6.3, 0.015 * 6.3);
    EXPECT_GT(b.Step(s).frequency_updates, 0);
    a.Reset();
    b.Reset();
  }
}

}  // namespace
}  // namespace crane::controller
