// The hydraulics library's components on their own (no MuJoCo): the fluid, the orifice, the
// directional and counterbalance valves, each against the law it claims, with the tolerances stated.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "hydraulics/circuit.h"
#include "hydraulics/orifice.h"
#include "tests/hydraulics_params.h"

namespace crane::hydraulics {
namespace {

using namespace test;  // the MJCF's circuits

TEST(Fluid, EntrainedAirSoftensTheOilAtLowPressureOnly) {
  const Fluid f = Oil();
  // Near liquid stiffness at working pressure, far softer near atmospheric.
  EXPECT_NEAR(f.BulkModulus(200e5), f.bulk_liquid, 0.03 * f.bulk_liquid);
  EXPECT_LT(f.BulkModulus(0.0), 0.05 * f.bulk_liquid);
  double previous = 0.0;
  for (double p = f.p_min; p <= 300e5; p += 1e5) {
    const double b = f.BulkModulus(p);
    EXPECT_GT(b, previous) << "p = " << p;
    EXPECT_GT(b, 0.0);
    previous = b;
  }
  // Without air it is the liquid's.
  Fluid pure = Oil();
  pure.air_fraction = 0.0;
  EXPECT_DOUBLE_EQ(pure.BulkModulus(1e5), pure.bulk_liquid);
}

TEST(Orifice, TurbulentFarFromZeroLaminarAtZero) {
  const double k = FlowCoefficient(40.0 / 60000, 10e5), dpt = 0.5e5;
  // Square-root law within (dp_t/dp)^2 / 4: 0.25% once the drop is 10x the transition.
  for (double dp : {5e5, 10e5, 100e5}) {
    EXPECT_NEAR(OrificeFlow(k, dp, dpt), k * std::sqrt(dp), 0.26 * (dpt / dp) * (dpt / dp) * k * std::sqrt(dp));
    EXPECT_DOUBLE_EQ(OrificeFlow(k, -dp, dpt), -OrificeFlow(k, dp, dpt));
  }
  // Finite slope k / sqrt(dp_t) at zero, and the analytic slope everywhere.
  EXPECT_DOUBLE_EQ(OrificeFlowSlope(k, 0.0, dpt), k / std::sqrt(dpt));
  for (double dp : {-3e5, -1e4, 0.0, 2e3, 7e4, 4e6}) {
    const double h = 1.0;
    const double fd = (OrificeFlow(k, dp + h, dpt) - OrificeFlow(k, dp - h, dpt)) / (2 * h);
    EXPECT_NEAR(OrificeFlowSlope(k, dp, dpt), fd, 1e-6 * std::abs(fd)) << "dp = " << dp;
  }
}

// Eq. 66 as the paper writes it, to check that the valve's deadband is what
// the controller's compensation inverts.
double Eq66(double u, double up, double un, double transition = 0.01) {
  if (u > 0) return std::min(up + (1 - up) * u, up / transition * u);
  return std::max(un + (1 + un) * u, -un / transition * u);
}

TEST(DirectionalValve, DeadbandIsTheOneEq66Inverts) {
  DirectionalValveParams v = Valve();
  v.deadband_out = 0.24;  // Table 6, main
  v.deadband_in = -0.22;
  // Inside the deadband nothing opens.
  for (double s = -0.22; s <= 0.24; s += 0.01) EXPECT_EQ(SpoolOpening(v, s), 0.0) << s;
  // Past the transition region, opening(eq66(u)) = u.
  for (double u = -1.0; u <= 1.0 + 1e-12; u += 0.05) {
    if (std::abs(u) < 0.011) continue;
    EXPECT_NEAR(SpoolOpening(v, Eq66(u, 0.24, -0.22)), u, 1e-12) << u;
  }
}

TEST(DirectionalValve, FlowIsLoadIndependentWhileTheMarginLasts) {
  const DirectionalValveParams v = Valve();
  const LoadSensingSupply s = Supply();
  for (double p : {0.0, 50e5, 150e5, s.max_pressure - s.margin}) {
    EXPECT_NEAR(MeterInFlow(v, s, 1.0, p), v.rated_flow, 1e-9 * v.rated_flow) << p;
    EXPECT_NEAR(MeterInFlow(v, s, 0.4, p), 0.4 * v.rated_flow, 1e-9 * v.rated_flow) << p;
  }
  // Past the cut-off minus the metering drop the flow falls, and stops at the cut-off.
  const double near = s.max_pressure - 0.25 * v.metering_dp;
  EXPECT_LT(MeterInFlow(v, s, 1.0, near), 0.7 * v.rated_flow);
  EXPECT_GT(MeterInFlow(v, s, 1.0, near), 0.3 * v.rated_flow);
  EXPECT_EQ(MeterInFlow(v, s, 1.0, s.max_pressure + 1e5), 0.0);
}

TEST(DirectionalValve, SpoolRespondsAsASecondOrderSystem) {
  DirectionalValveParams v = Valve();
  double x = 0.0, xd = 0.0, peak = 0.0, t98 = -1.0;
  const double dt = 1e-3;
  for (int i = 1; i <= 1000; ++i) {
    SpoolStep(v, 1.0, dt, x, xd);
    peak = std::max(peak, x);
    if (t98 < 0 && x >= 0.98) t98 = i * dt;
  }
  // zeta 0.8: overshoot exp(-pi z / sqrt(1 - z^2)) = 1.5%; 98% in ~0.07 s.
  EXPECT_NEAR(peak - 1.0, 0.015, 0.003);
  EXPECT_GT(t98, 0.04);
  EXPECT_LT(t98, 0.1);
  EXPECT_NEAR(x, 1.0, 1e-6);
}

TEST(CounterbalanceValve, OpensOnLoadPlusPilotAboveCrack) {
  CounterbalanceParams c = Cbv();
  c.crack_pressure = 250e5;
  c.pilot_ratio = 8.0;
  EXPECT_EQ(CounterbalanceOpening(c, 200e5, 0.0), 0.0);  // load alone stays held
  EXPECT_EQ(CounterbalanceOpening(c, 150e5, 12e5), 0.0);  // 150 + 96 < 250
  EXPECT_GT(CounterbalanceOpening(c, 150e5, 14e5), 0.0);  // 150 + 112 > 250
  EXPECT_EQ(CounterbalanceOpening(c, 150e5, 20e5), 1.0);  // past the band
  EXPECT_NEAR(CounterbalanceCoefficient(c, 1.0), FlowCoefficient(c.rated_flow, c.rated_dp), 1e-18);
}

TEST(Fluid, BulkModulusSlopeIsTheDerivative) {
  const Fluid f = Oil();
  for (double p : {f.p_min + 100.0, -0.5e5, -1e3, 0.0, 2e4, 1e5, 10e5, 100e5, 300e5}) {
    double slope = 0.0;
    const double b = f.BulkModulus(p, &slope);
    EXPECT_EQ(b, f.BulkModulus(p));
    const double h = 1.0;
    const double fd = (f.BulkModulus(p + h) - f.BulkModulus(p - h)) / (2 * h);
    EXPECT_NEAR(slope, fd, 1e-6 * std::abs(fd)) << "p = " << p;
  }
  double slope = 1.0;
  f.BulkModulus(f.p_min - 1e3, &slope);  // on the vapour floor beta is constant
  EXPECT_EQ(slope, 0.0);
}

}  // namespace
}  // namespace crane::hydraulics
