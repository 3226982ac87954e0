// The valves' learned opening edges (controller.deadband_adaptation_rate, not in the paper) on a
// cylinder behind a valve whose deadband is not the one eq. 66 inverts, no MuJoCo: a moving
// reference followed without the lag the wrong edge leaves, the edge learned one way serving the
// other, nothing learned from a valve that is as believed, and in the static compensation's fade-in
// a lag alone teaches (controller.deadband_fade_in_rate).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "controller/deflection_controller.h"
#include "controller/estimator/estimator.h"

#include "tests/small_network.h"
#include "tests/valve_plant.h"

namespace crane::controller {
namespace {

struct Following {
  double lag_mm = 0.0;   // largest |reference - position| over the last part of each stroke [mm]
  double scale = 0.0;    // the main valve's learned widening at the end [-]
};

// The main cylinder out 60 mm in 12 s, and (if `back`) in again in the next 12 s, behind a valve
// whose deadband is plant_scale x Table 6's: velocity = 1/k_ff x (the opening beyond the plant's
// deadband), as integral_test's with Table 7's k_ff each way. The lag is measured over 6-10 s of
// each stroke, where the minimum-jerk reference moves at 7.5-2 mm/s.
Following Follow(double rate, double plant_scale, bool back) {
  ControllerConfig cfg;
  cfg.deadband_adaptation_rate = {rate, 0.0, 0.0};
  DeflectionController c(cfg, nullptr);
  const std::array<double, 3> a{0.40, 0.6151, 3.0}, b{0.46, 0.6151, 3.0};
  CraneState s;
  s.position = a;
  Following f;
  for (int leg = 0; leg < (back ? 2 : 1); ++leg) {
    const double t0 = 12.0 * leg;
    c.SetPath(Trajectory(leg == 0 ? a : b, leg == 0 ? b : a, t0, 12.0));
    for (int k = 0; k < 1200; ++k) {
      s.time = t0 + k * 0.01;
      const auto& out = c.Step(s);
      s.position[0] += test::CylinderVelocity(cfg, 0, plant_scale, out.command.u[0]) * 0.01;
      if ((leg == 1 || !back) && k >= 600 && k <= 1000) {
        f.lag_mm = std::max(f.lag_mm, std::abs(out.reference[0] - s.position[0]) * 1e3);
      }
      f.scale = out.edge_scale;
    }
  }
  return f;
}

TEST(ValveEdges, AMovingCylinderFollowsWithoutTheLagAWiderValveLeaves) {
  const Following off = Follow(0.0, 1.1, false), on = Follow(5.0, 1.1, false);
  std::printf("[ figures  ] valve 1.1 x Table 6, first out-stroke: lag %.3f mm fixed, %.3f mm learned "
              "(widening %.4f)\n", off.lag_mm, on.lag_mm, on.scale);
  // The wrong edge costs up to (0.1 x 0.24) / (1 - 0.24) / k_p = 2.1 mm. Learning at 5 / (m s), the
  // edge's error decays with (1 - u+) k_p / 5 = 2.3 s: within the first stroke the lag is halved at
  // least, and the widening is the plant's at its end.
  EXPECT_GT(off.lag_mm, 1.5);
  EXPECT_LT(on.lag_mm, 0.5 * off.lag_mm);
  EXPECT_NEAR(on.scale, 0.1, 0.03) << "the plant's widening";
}

TEST(ValveEdges, TheEdgeLearnedOneWayServesTheOther) {
  // Back in after the out-stroke: the in-edge (Table 6's -0.22) widened by what the out-stroke taught.
  const Following off = Follow(0.0, 1.1, true), on = Follow(5.0, 1.1, true);
  std::printf("[ figures  ] valve 1.1 x Table 6, in-stroke after the out-stroke: lag %.3f mm fixed, %.3f mm "
              "learned\n", off.lag_mm, on.lag_mm);
  EXPECT_GT(off.lag_mm, 1.5);
  EXPECT_LT(on.lag_mm, 0.2 * off.lag_mm);
}

TEST(ValveEdges, ANarrowerValveNarrowsItsEdgeAndAnExactOneIsLeftAlone) {
  const Following narrow = Follow(5.0, 0.9, true), exact = Follow(5.0, 1.0, true);
  std::printf("[ figures  ] widening learned: %.4f (valve 0.9 x Table 6), %.4f (exact); lag %.3f / %.3f mm\n",
              narrow.scale, exact.scale, narrow.lag_mm, exact.lag_mm);
  EXPECT_NEAR(narrow.scale, -0.1, 0.03);
  EXPECT_LT(std::abs(exact.scale), 0.02);
  EXPECT_LT(exact.lag_mm, 0.3);
  EXPECT_LT(narrow.lag_mm, 0.4);
}

TEST(ValveEdges, TheLearnedWideningIsBoundedAndOffInThePapersConfiguration) {
  EXPECT_NEAR(Follow(5.0, 1.5, false).scale, ControllerConfig{}.deadband_adaptation_limit, 1e-12);
  for (double r : ControllerConfig::Paper().deadband_adaptation_rate) EXPECT_EQ(r, 0.0);
}

// With static compensation its fade-in changes the loaded crane's references fast (the unloaded
// crane's not at all): main and knuckle follow it behind valves plant_scale x Table 6. In the fade-in
// only deadband_fade_in_rate (the knuckle's) teaches, and only a lag; then the path's own motion.
struct FadeIn {
  double worst_mm = 0.0;              // largest |modified reference - position| in the fade-in [mm]
  double least = 0.0, most = 0.0;     // the widening's extremes in the fade-in [-]
  double knuckle_lag_mm = 0.0;        // the knuckle's largest |error| over the second after it [mm]
  double after = 0.0;                 // the widening at 12 s [-]
};

FadeIn RunFadeIn(double plant_scale, const std::array<double, 3>& fade_rate) {
  const DeflectionEstimator estimator(test::SmallNetwork(), {}, std::nullopt);
  ControllerConfig cfg;
  cfg.static_compensation = true;
  cfg.dynamic_compensation = cfg.payload_adaptation = false;
  cfg.deadband_fade_in_rate = fade_rate;
  DeflectionController c(cfg, controller::NominalGeometry(), &estimator);
  const std::array<double, 3> a{0.40, 0.60, 3.0}, b{0.46, 0.60, 3.0};
  c.SetPath(Trajectory(a, b, 0.5, 12.0));
  CraneState s;
  s.position = a;
  FadeIn f;
  for (int k = 0; k < 1200; ++k) {
    s.time = k * 0.01;
    const auto& out = c.Step(s);
    for (int i = 0; i < 2; ++i) s.position[i] += test::CylinderVelocity(cfg, i, plant_scale, out.command.u[i]) * 0.01;
    const double knuckle = out.modified_reference[1] - s.position[1];
    if (s.time < cfg.static_fade_in_s) {
      f.least = std::min(f.least, out.edge_scale);
      f.most = std::max(f.most, out.edge_scale);
      for (int i = 0; i < 2; ++i) {
        f.worst_mm = std::max(f.worst_mm, std::abs(out.modified_reference[i] - s.position[i]) * 1e3);
      }
    } else if (s.time < cfg.static_fade_in_s + 1.0) {
      f.knuckle_lag_mm = std::max(f.knuckle_lag_mm, std::abs(knuckle) * 1e3);
    }
    f.after = out.edge_scale;
  }
  return f;
}

TEST(ValveEdges, AKnuckleLaggingInTheFadeInWidensTheEdgesItNeedsAfterIt) {
  const FadeIn off = RunFadeIn(1.1, {0.0, 0.0, 0.0}), on = RunFadeIn(1.1, ControllerConfig{}.deadband_fade_in_rate);
  std::printf("[ figures  ] valves 1.1 x Table 6: in the fade-in error up to %.3f mm, widening %.4f (rate 0: %.4f);"
              " the knuckle's lag in the second after it %.3f mm (rate 0: %.3f); at 12 s %.4f\n",
              on.worst_mm, on.most, off.most, on.knuckle_lag_mm, off.knuckle_lag_mm, on.after);
  // Without the fade-in's rate nothing is learned there although the cylinders lag (the path's
  // learning waits for the fade-in's end), and the path teaches afterwards.
  EXPECT_GT(off.worst_mm, 2e3 * ControllerConfig{}.deadband_adaptation_deadzone) << "something to teach";
  EXPECT_EQ(off.most, 0.0);
  EXPECT_EQ(off.least, 0.0);
  EXPECT_GT(off.after, 0.05) << "the path teaches";
  // With it the knuckle's lag widens the bank in the fade-in, and the knuckle enters the path closer.
  EXPECT_GT(on.most, 0.02);
  EXPECT_LT(on.knuckle_lag_mm, 0.7 * off.knuckle_lag_mm);
  EXPECT_NEAR(on.after, off.after, 0.03) << "the same edge in the end";
}

TEST(ValveEdges, ALeadInTheFadeInTeachesNothing) {
  // Valves 0.9 x Table 6: the cylinders lead the fade-in; a narrower edge is learned on the path only.
  const FadeIn narrow = RunFadeIn(0.9, ControllerConfig{}.deadband_fade_in_rate);
  std::printf("[ figures  ] valves 0.9 x Table 6: in the fade-in error up to %.3f mm, widening %.4f .. %.4f;"
              " at 12 s %.4f\n", narrow.worst_mm, narrow.least, narrow.most, narrow.after);
  EXPECT_GE(narrow.least, 0.0);
  EXPECT_LT(narrow.after, -0.05) << "the path narrows it";
  for (double r : ControllerConfig::Paper().deadband_fade_in_rate) EXPECT_EQ(r, 0.0);
}

}  // namespace
}  // namespace crane::controller
