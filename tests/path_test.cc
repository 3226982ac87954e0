// The controller's path blocks against hand-computed cases (no MuJoCo): eq. 66's
// deadband inverse and the synchronized quintic path.
#include <gtest/gtest.h>

#include <cmath>

#include "controller/path/deadband.h"
#include "controller/path/oil_compression.h"
#include "controller/path/trajectory.h"

namespace crane::controller {
namespace {

TEST(Deadband, Eq66AtAndAroundTheEdges) {
  const Deadband d{0.24, -0.22, 0.01};  // Table 6, main
  EXPECT_EQ(CompensateDeadband(d, 0.0), 0.0);
  // Inside the transition region: the straight line to the deadband edge.
  EXPECT_DOUBLE_EQ(CompensateDeadband(d, 0.005), 0.12);
  EXPECT_DOUBLE_EQ(CompensateDeadband(d, 0.01), 0.24);
  EXPECT_DOUBLE_EQ(CompensateDeadband(d, -0.005), -0.11);
  EXPECT_DOUBLE_EQ(CompensateDeadband(d, -0.01), -0.22);
  // Past it: the deadband plus the rest of the range.
  EXPECT_DOUBLE_EQ(CompensateDeadband(d, 0.5), 0.24 + 0.76 * 0.5);
  EXPECT_DOUBLE_EQ(CompensateDeadband(d, 1.0), 1.0);
  EXPECT_DOUBLE_EQ(CompensateDeadband(d, -0.5), -0.22 - 0.78 * 0.5);
  EXPECT_DOUBLE_EQ(CompensateDeadband(d, -1.0), -1.0);
  // The two branches meet where u+ + (1 - u+) u = u+ u / u~: continuous there.
  const double cross = 0.24 / (0.24 / 0.01 - 0.76);
  EXPECT_NEAR(CompensateDeadband(d, cross - 1e-12), CompensateDeadband(d, cross + 1e-12), 1e-9);
  // Continuous and monotonic everywhere.
  double prev = CompensateDeadband(d, -1.0);
  for (double u = -1.0 + 1e-4; u <= 1.0; u += 1e-4) {
    const double v = CompensateDeadband(d, u);
    EXPECT_GE(v, prev - 1e-15) << u;
    EXPECT_LT(v - prev, 24.0 * 1e-4 + 1e-12) << u;  // slope at most u+ / u~
    prev = v;
  }
}

TEST(Trajectory, SmoothSynchronizedQuintic) {
  const Vec3 a{0.395, 0.6151, 4.168}, b{0.4869, 0.6161, 2.015};
  const Vec3 vmax{1 / 30.16, 1 / 26.51, 1 / 3.7};
  const double T = Trajectory::Duration(a, b, vmax, 0.75);
  const Trajectory t(a, b, 1.0, T);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(t.Sample(0.0).position[i], a[i]);
    EXPECT_EQ(t.Sample(1.0 + T + 1.0).position[i], b[i]);
    EXPECT_EQ(t.Sample(1.0).velocity[i], 0.0);
    EXPECT_NEAR(t.Sample(1.0 + T / 2).position[i], 0.5 * (a[i] + b[i]), 1e-12);
    EXPECT_NEAR(std::abs(t.Sample(1.0 + T / 2).velocity[i]), 1.875 * std::abs(b[i] - a[i]) / T, 1e-12);
    EXPECT_LE(std::abs(t.Sample(1.0 + T / 2).velocity[i]), 0.75 * vmax[i] + 1e-12);
  }
  // The telescope (largest stroke over speed) sets the duration.
  EXPECT_NEAR(1.875 * 2.153 / T, 0.75 / 3.7, 1e-12);
}

// The oil columns' compression (beyond the paper) on pressures whose answer is known: a ramp of
// the metered chamber's pressure gives -V / (beta A) times its rate once the two low-pass stages
// have followed it; the other chamber, a cylinder at rest and a constant pressure give none; the
// first sample is not a step.
TEST(OilCompression, ARampOfTheMeteredChambersPressureGivesMinusVOverBetaATimesItsRate) {
  OilCompressionConfig c;
  c.enabled = true;
  OilCompression oil(0.01, c);
  const OilColumn& m = kNominalOilColumns[0];
  const std::array<double, 3> x{0.45, 0.62, 3.0};
  const double rate = -2e5;  // -2 bar/s on main's a side
  std::array<double, 2> v{};
  for (int k = 0; k <= 1000; ++k) {
    const double t = k * 0.01;
    v = oil.Step(x, {130e5 + rate * t, 116e5, 1e5}, {10e5, 10e5, 10e5}, {0.005, 0.0, -0.1});
    if (k == 0) {
      EXPECT_EQ(v[0], 0.0) << "from rest, no step";
    }
  }
  const double volume = m.dead_a + m.area_a * (x[0] - m.min_position);
  EXPECT_NEAR(v[0], -volume / (c.bulk_modulus * m.area_a) * rate, 1e-3 * std::abs(v[0]));
  EXPECT_GT(v[0], 0.0) << "the pressure falls: the oil expands and the piston runs ahead";
  // By hand: 8.34 l / (1.6e9 Pa x 0.0201 m^2) x 2 bar/s = 5.19e-5 m/s, 0.8 mm over the lab path's 16 s.
  EXPECT_NEAR(v[0], 5.19e-5, 0.01e-5);
  EXPECT_EQ(v[1], 0.0) << "the knuckle is at rest";
  // Moving in, the b side is metered: a's ramp does not count, b's does (with the opposite sign).
  OilCompression in(0.01, c);
  for (int k = 0; k <= 1000; ++k) {
    v = in.Step(x, {130e5 + rate * k * 0.01, 116e5, 1e5}, {10e5 + 1e5 * k * 0.01, 10e5, 10e5}, {-0.005, 0, 0});
  }
  const double stroke = m.max_position - m.min_position;
  const double volume_b = m.dead_b + m.area_b * (stroke - (x[0] - m.min_position));
  EXPECT_NEAR(v[0], volume_b / (c.bulk_modulus * m.area_b) * 1e5, 1e-3 * std::abs(v[0]));
  // A constant pressure: nothing, whichever way.
  OilCompression flat(0.01, c);
  for (int k = 0; k <= 100; ++k) v = flat.Step(x, {130e5, 116e5, 1e5}, {10e5, 10e5, 10e5}, {0.005, -0.005, 0});
  EXPECT_EQ(v[0], 0.0);
  EXPECT_EQ(v[1], 0.0);
}

}  // namespace
}  // namespace crane::controller
