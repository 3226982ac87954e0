// The cylinder loops on a reference slower than any valve past eq. 66's transition moves its
// cylinder (docs/controller.md, "During the motion"): the knuckle retracting at 0.2 mm/s on
// average (0.375 mm/s at the peak of the minimum-jerk path; the feedforward's 0.0055 is inside
// the transition 0.01), on the simulated crane, ideal sensors, no compensators.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "scenario/scenario.h"
#include "sim/model.h"
#include "studies/lockstep.h"

namespace crane::studies {
namespace {

// Largest |x_knuckle - reference| [mm] over [from, to] s of a run, the reference one of its trace's
// columns (ref_knuckle_m, modref_knuckle_m).
double KnuckleErrorMm(const RunResult& r, const char* reference, double from, double to) {
  const auto &x = Column(r, "x_knuckle_m"), &ref = Column(r, reference);
  double worst = 0.0;
  int rows = 0;
  for (size_t k = 0; k < r.time.size(); ++k) {
    if (r.time[k] < from || r.time[k] > to) continue;
    worst = std::max(worst, std::abs(x[k] - ref[k]) * 1e3);
    ++rows;
  }
  EXPECT_GT(rows, 100) << r.name;
  return worst;
}

TEST(SlowMotion, IntegralHoldsTheValveAtItsEdgeInsteadOfStickAndSlip) {
  const auto model = sim::LoadModel(sim::DefaultModelPath(), {});
  auto lag = [&](bool slow) {
    RunSpec s;
    s.name = slow ? "slow" : "rest-only";
    s.payload_kg = 581.0;
    s.from = {0.45, 0.626, 3.0};
    s.to = {0.45, 0.622, 3.0};
    s.path_start = 0.5;
    s.path_duration = 20.0;
    s.duration = 22.0;
    s.controller.static_compensation = s.controller.dynamic_compensation = false;
    s.controller.integral_in_slow_motion = slow;
    const auto r = RunLockstep(model.get(), s, nullptr, "");
    EXPECT_TRUE(r.completed) << r.failure;
    EXPECT_THROW(Column(r, "x_knuckle"), std::out_of_range) << "a column the trace has not";
    // From 8 s: the integral has found the valve's edge once (the first 0.2 mm are the same).
    return KnuckleErrorMm(r, "ref_knuckle_m", 8.0, 14.0);
  };
  const double before = lag(false), after = lag(true);
  std::printf("[ figures  ] knuckle at 0.2 mm/s, 8-14 s: lag up to %.3f mm reset at every crossing, %.3f mm with "
              "the integral in slow motion\n", before, after);
  EXPECT_GT(before, 0.15) << "stick and slip: the integral thrown away at every crossing";
  EXPECT_LT(after, 0.06);
}

// After the path the cylinders are at rest although the knuckle's modified reference still moves:
// the payload adaptation's scale steps at rest, its reference by ~4 um at a time (0.4 mm/s for one
// step), faster than integral_rest_velocity. Taken for slow motion, the integral was reset at
// every step against its push and the knuckle stayed 0.15 mm off its reference for the last 19 s
// (section 6's path, realistic transducers). At rest after the path the crossing reset holds.
TEST(SlowMotion, AfterThePathTheIntegralClosesTheErrorWhileThePayloadScaleMoves) {
  auto sc = scenario::LoadScenario(scenario::ScenarioDir() + "/realistic/lab-path.yaml");
  const auto est = scenario::EstimatorFor(sc);
  ASSERT_TRUE(est && est->payload_model());
  sc.run.from = {0.395, 0.615, 4.0};  // section 6's path
  sc.run.to = {0.445, 0.665, 2.0};
  sc.run.path_duration = 0.0;
  auto& c = sc.run.controller;
  ASSERT_TRUE(c.static_compensation && c.payload_adaptation);
  c.integral_in_slow_motion = true;
  c.compression.enabled = true;
  sc.run.duration = 34.0;
  const auto model = sim::LoadModel(sim::DefaultModelPath(), sc.run.plugin_overrides);
  const RunResult r = RunLockstep(model.get(), sc.run, &*est, "");
  ASSERT_TRUE(r.completed) << r.failure;
  const double end = sc.run.path_start + PathDuration(sc.run.from, sc.run.to, sc.run.speed_fraction);
  const double after = KnuckleErrorMm(r, "modref_knuckle_m", end + 5.0, sc.run.duration);
  std::printf("[ figures  ] section 6's path, realistic: knuckle within %.3f mm of its reference from 5 s after the "
              "path's end (%.1f s)\n", after, end);
  EXPECT_LT(after, 0.05);
}

}  // namespace
}  // namespace crane::studies
