// The cylinder loops' integral action (not in the paper) against hand-computed cases, no MuJoCo: what
// it closes, its deadzone and crossing reset, its preload at the path's and the fade-in's end, its
// settling rate after the path.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <optional>

#include "controller/deflection_controller.h"
#include "controller/estimator/estimator.h"

#include "tests/small_network.h"
#include "tests/valve_plant.h"

namespace crane::controller {
namespace {

using test::SmallNetwork;

// A cylinder behind a valve whose deadband is wider than the Table 6 value
// eq. 66 inverts: velocity = v_max * (the opening beyond the plant's
// deadband). The proportional loop stops short of its reference, by at most
// the error whose eq. 66 command just reaches the plant's deadband,
// (1.1 - 1) 0.24 / (1 - 0.24) / k_p = 2.1 mm; the integral action (not in
// the paper) closes the gap.
double SettledError(const std::array<double, 3>& ki, double plant_scale) {
  ControllerConfig cfg;
  cfg.ki = ki;
  DeflectionController c(cfg, nullptr);
  const double target = 0.45, v_max = 1.0 / 30.16;  // main cylinder, 1/k_ff of Table 7 [m/s]
  c.SetPath(Trajectory({0.40, 0.6151, 3.0}, {target, 0.6151, 3.0}, 0.0, 3.0));
  CraneState s;
  s.position = {0.40, 0.6151, 3.0};
  for (int k = 0; k < 2500; ++k) {  // 3 s of path, 22 s of rest
    s.time = k * 0.01;
    const double u = c.Step(s).command.u[0];
    s.position[0] += v_max * test::ValveOpening(cfg.deadband[0], plant_scale, u) * 0.01;
  }
  return target - s.position[0];
}

TEST(Controller, IntegralActionClosesTheGapAWiderDeadbandLeaves) {
  const double p_only = SettledError({0, 0, 0}, 1.1);
  const double with_i = SettledError({7.5, 10, 1}, 1.1);
  std::printf("[ figures  ] valve 1.1 x Table 6: %.3f mm left by the proportional loop, %.3f mm with the integral\n",
              p_only * 1e3, with_i * 1e3);
  EXPECT_GT(p_only, 0.3e-3) << "a gap the proportional loop cannot close";
  EXPECT_LT(p_only, 0.1 * 0.24 / 0.76 / 15.0 + 1e-6);
  // The integral creeps (its rate is k_i times the error, here 0.73 -> 0.11 mm in 22 s of rest);
  // for the first 10 s after the path its settling rate takes it to the valve's edge within 3 s
  // (integral_settle_time, below): 0.73 -> 0.00 mm.
  EXPECT_LT(std::abs(with_i), 0.2 * p_only) << "p only " << p_only;
  // With the deadband the controller assumes, both settle on the reference.
  EXPECT_LT(std::abs(SettledError({0, 0, 0}, 1.0)), 0.1e-3);
  EXPECT_LT(std::abs(SettledError({7.5, 10, 1}, 1.0)), 0.1e-3);
}

// The integral holds within its dead zone, and is reset when the cylinder
// crosses its reference: a valve opens sharply past its deadband, and an
// integral wound up while the cylinder crept would carry it on past.
TEST(Controller, IntegralHoldsInItsDeadzoneAndResetsWhenTheCylinderCrosses) {
  ControllerConfig cfg;
  cfg.ki = {15, 20, 2};
  cfg.integral_deadzone = 1e-5;
  DeflectionController c(cfg, nullptr);
  const std::array<double, 3> at{0.45, 0.6151, 3.0};
  c.SetPath(Trajectory(at, at, 0.0, 1.0));  // resting reference
  CraneState s;
  s.position = at;
  s.position[0] = at[0] - 1e-3;  // 1 mm short
  double u_fb = 0;
  for (int k = 0; k < 100; ++k) {
    s.time = k * 0.01;
    u_fb = c.Step(s).u_fb[0];
  }
  // 1 s of a 1 mm error: k_p e + k_i e t = 15e-3 + 15e-3 (the first step integrates too).
  EXPECT_NEAR(u_fb, 15.0 * 1e-3 + 15.0 * 1e-3 * 1.0, 1e-9);
  // Within the dead zone the integral holds what it has.
  s.position[0] = at[0] - 5e-6;
  s.time = 1.00;
  const double held = c.Step(s).u_fb[0] - 15.0 * 5e-6;
  s.time = 1.01;
  EXPECT_NEAR(c.Step(s).u_fb[0] - 15.0 * 5e-6, held, 1e-12);
  EXPECT_NEAR(held, 15e-3, 1e-9);
  // Past the reference: the integral is gone, only the proportional term is left.
  s.position[0] = at[0] + 0.5e-3;
  s.time = 1.02;
  EXPECT_NEAR(c.Step(s).u_fb[0], -15.0 * 0.5e-3, 1e-12);
  // And it integrates again from zero, the other way.
  s.time = 1.03;
  EXPECT_NEAR(c.Step(s).u_fb[0], -15.0 * 0.5e-3 - 15.0 * 0.5e-3 * 0.01, 1e-12);
}

// At the path's end a cylinder 50 um short has its integral set once to integral_preload of eq.
// 66's u~ less its proportional part; then it integrates as at any rest. Closed loop on a valve
// with the deadband the controller assumes, the last 50 um take about 1 s instead of ~13
// (u~ / (k_i e) from zero). The settling rate (integral_settle_time) off, to see the preload alone.
double SecondsToClose(ControllerConfig cfg, double short_by, double* first_u_fb = nullptr) {
  DeflectionController c(cfg, nullptr);
  const double target = 0.45, v_max = 1.0 / 30.16;
  c.SetPath(Trajectory({0.40, 0.6151, 3.0}, {target, 0.6151, 3.0}, 0.0, 3.0));
  CraneState s;
  for (int k = 0; k < 3000; ++k) {
    s.time = k * 0.01;
    if (k < 300) {  // on the path, then short of its end
      s.position = c.Step(s).reference;
      continue;
    }
    if (k == 300) s.position = {target - short_by, 0.6151, 3.0};
    const auto& out = c.Step(s);
    if (k == 300 && first_u_fb) *first_u_fb = out.u_fb[0];
    if (std::abs(target - s.position[0]) < 1e-5) return s.time - 3.0;
    s.position[0] += v_max * test::ValveOpening(cfg.deadband[0], 1.0, out.command.u[0]) * 0.01;
  }
  return INFINITY;
}

ControllerConfig Preload(double preload, double settle_time) {
  ControllerConfig cfg;  // k_p 15, k_i 15, u~ 0.01 on the main cylinder
  cfg.integral_preload = preload;
  cfg.integral_settle_time = {settle_time, settle_time, 0.0};
  return cfg;
}

TEST(Controller, AtThePathsEndTheIntegralStartsNearTheValvesEdge) {
  double u_preload = 0, u_none = 0;
  const double with = SecondsToClose(Preload(0.9, 0.0), 50e-6, &u_preload);
  const double without = SecondsToClose(Preload(0.0, 0.0), 50e-6, &u_none);
  std::printf("[ figures  ] 50 um at the path's end closed in %.2f s with the preload, %.2f s without\n", with,
              without);
  // The step after the end: k_p e + (0.9 u~ - k_p e) + k_i e dt; without, k_p e + k_i e dt and the
  // little the slow final approach left (the cylinder a step behind its reference: 1.6e-6).
  EXPECT_NEAR(u_preload, 0.9 * 0.01 + 15.0 * 50e-6 * 0.01, 1e-9);
  EXPECT_NEAR(u_none, 15.0 * 50e-6 + 15.0 * 50e-6 * 0.01, 1e-5);
  // To the valve's edge: 0.1 u~ / (k_i e) = 1.3 s against u~ / (k_i e) = 13.3 s, then the creep.
  EXPECT_GT(without, 13.3);
  EXPECT_LT(with, without - 10.0);
}

// After the path's end the integral grows at least at u~ / integral_settle_time (3 s), whatever k_i e:
// a cylinder 25 um short with its integral at zero (a crossing reset it, or no preload) reaches the
// valve's edge in (u~ - k_p e) / (u~ / 3 s) = 2.9 s, not (u~ - k_p e) / (k_i e) = 25.7 s.
TEST(Controller, AfterThePathTheIntegralReachesTheValvesEdgeWithinTheSettlingTime) {
  double u_first = 0;
  const double settling = SecondsToClose(Preload(0.0, 3.0), 25e-6, &u_first);
  const double plain = SecondsToClose(Preload(0.0, 0.0), 25e-6);
  std::printf("[ figures  ] 25 um after the path's end closed in %.2f s at the settling rate, %.2f s without\n",
              settling, plain);
  EXPECT_NEAR(u_first, 15.0 * 25e-6 + 0.01 / 3.0 * 0.01, 1e-5);  // k_p e + (u~ / 3 s) dt
  EXPECT_GT(settling, 2.8);
  EXPECT_LT(settling, 4.0);
  EXPECT_GT(plain, 25.0);
  // Beyond the settling window (10 s after the path's end) the plain rate again: a cylinder knocked
  // 25 um off there.
  ControllerConfig cfg = Preload(0.0, 3.0);
  DeflectionController c(cfg, nullptr);
  const std::array<double, 3> at{0.45, 0.6151, 3.0};
  c.SetPath(Trajectory(at, at, 0.0, 1.0));  // ends at 1 s
  CraneState s;
  s.position = at;
  s.position[0] -= 25e-6;
  std::array<double, 2> step{};
  for (const double t : {5.0, 12.0}) {  // within the window, beyond it
    s.time = t;
    const double before = c.Step(s).u_fb[0];
    s.time = t + 0.01;
    step[t > 11.0] = c.Step(s).u_fb[0] - before;
  }
  EXPECT_NEAR(step[0], 0.01 / 3.0 * 0.01, 1e-12);
  EXPECT_NEAR(step[1], 15.0 * 25e-6 * 0.01, 1e-12);
}

// The static compensation's fade-in (2 s) moves the knuckle's reference by millimetres; a knuckle it
// leaves 0.1 mm past has its integral set once near the valve's edge, as at the path's end.
double KnuckleFeedbackAfterTheFadeIn(double preload) {
  const DeflectionEstimator e(SmallNetwork(), {}, std::nullopt);
  ControllerConfig cfg;
  cfg.static_compensation = true;
  cfg.dynamic_compensation = cfg.payload_adaptation = false;
  cfg.integral_preload = preload;
  DeflectionController c(cfg, controller::NominalGeometry(), &e);
  const std::array<double, 3> at{0.4869, 0.6161, 2.015};
  c.SetPath(Trajectory(at, at, 0.5, 30.0));  // a hold: the path "moves" until 30.5 s
  CraneState s;
  s.position = at;
  double u_fb = NAN;
  for (int k = 0; k <= 200; ++k) {
    s.time = k * 0.01;
    const auto& out = c.Step(s);
    u_fb = out.u_fb[1];
    s.position = out.modified_reference;  // on the reference at every step until the fade's end ...
    if (k == 199) s.position[1] += 1e-4;  // ... which it passes by 0.1 mm
  }
  return u_fb;
}

TEST(Controller, AtTheFadeInsEndTheIntegralStartsNearTheValvesEdge) {
  const double e = -1e-4, kp = 20.0, ki = 20.0;
  // The step at 2 s: k_p e + (-(0.9 u~ - k_p |e|)) + k_i e dt (e within 1e-10 m of -0.1 mm: the
  // fade's last step).
  EXPECT_NEAR(KnuckleFeedbackAfterTheFadeIn(0.9), -0.9 * 0.01 + ki * e * 0.01, 1e-8);
  // Without: the proportional part and what the steps before left (the reference a step ahead).
  EXPECT_NEAR(KnuckleFeedbackAfterTheFadeIn(0.0), kp * e, 5e-4);
}

}  // namespace
}  // namespace crane::controller
