// The oscillation watchdog (metrics/oscillation.h) on synthetic signals at
// 100 Hz: a sustained or growing swing beyond the band trips it, about three
// periods after the centre's window is full; a decaying ring, a swing inside
// the band, and a path's motion and stop never do.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <string>

#include "metrics/oscillation.h"

namespace crane::metrics {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The time it trips (-1: never in `seconds`), and its message.
double TripTime(const std::function<double(double)>& y, double seconds, std::string& why) {
  OscillationWatchdog w("tip z", 0.01);
  for (long k = 0; k * 0.01 <= seconds; ++k) {
    const double t = k * 0.01;
    if (w.Update(t, y(t), why)) return t;
  }
  return -1;
}

TEST(OscillationWatchdog, ASustainedSwingTripsAfterThreePeriods) {
  std::string why;
  const double at = TripTime([](double t) { return 3.2 + 0.01 * std::sin(2 * kPi * t / 2.0); }, 60, why);
  // The window fills at 5 s; six half-cycles of 1 s follow.
  EXPECT_GT(at, 5.0 + 5 * 1.0 - 1e-9) << why;
  EXPECT_LT(at, 5.0 + 7 * 1.0) << why;
  EXPECT_NE(why.find("oscillation: tip z swings +-"), std::string::npos) << why;
  EXPECT_NE(why.find("with a period of 2.00 s"), std::string::npos) << why;
  std::printf("[ figures  ] +-10 mm, 2 s period from t = 0: tripped at %.2f s: %s\n", at, why.c_str());
}

TEST(OscillationWatchdog, AGrowingSwingTrips) {
  std::string why;
  const double at = TripTime([](double t) { return 1e-3 * std::exp(0.2 * t) * std::sin(2 * kPi * t / 3.6); }, 60, why);
  ASSERT_GT(at, 0) << "a growing swing did not trip";
  // The crossings of a growing swing shift with its amplitude: the period is estimated, within 0.15 s.
  double amplitude = 0, period = 0, ratio = 0;
  ASSERT_EQ(std::sscanf(why.c_str(), "oscillation: tip z swings +-%lf mm with a period of %lf s (x%lf", &amplitude,
                        &period, &ratio),
            3)
      << why;
  EXPECT_NEAR(period, 3.6, 0.15) << why;
  EXPECT_NEAR(ratio, std::exp(0.2 * 3.6), 0.1) << why;  // x2.05 per period
}

TEST(OscillationWatchdog, ADecayingRingAPathAndASmallSwingDoNot) {
  std::string why;
  // A load impulse's ring: 50 mm, x0.8 per period of 1.5 s (the crane damps it).
  EXPECT_LT(TripTime(
                [](double t) {
                  return t < 10 ? 0.0 : 0.05 * std::pow(0.8, (t - 10) / 1.5) * std::sin(2 * kPi * (t - 10) / 1.5);
                },
                60, why),
            0)
      << why;
  // A minimum-jerk path of 2 m over 20 s, then rest.
  EXPECT_LT(TripTime(
                [](double t) {
                  const double s = std::clamp((t - 0.5) / 20.0, 0.0, 1.0);
                  return 2.0 * s * s * s * (10 + s * (-15 + 6 * s));
                },
                60, why),
            0)
      << why;
  // A sustained swing inside the band (+-0.8 mm).
  EXPECT_LT(TripTime([](double t) { return 8e-4 * std::sin(2 * kPi * t / 2.0); }, 60, why), 0) << why;
  // A slow drift back and forth (a period of 20 s: half-cycles longer than 5 s).
  EXPECT_LT(TripTime([](double t) { return 0.05 * std::sin(2 * kPi * t / 20.0); }, 120, why), 0) << why;
}

}  // namespace
}  // namespace crane::metrics
