// The payload adaptation's loop analysis (studies/adaptation_loop.h): the l1 bound computed right on
// responses whose total variation is known, and the shipped crane's loop at rest.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "scenario/scenario.h"
#include "sim/model.h"
#include "studies/adaptation_loop.h"

namespace crane::studies {
namespace {

// A first-order step response rises monotonically: its total variation is its final value. A
// second-order one, 1 - e^{-zeta w t} (cos w_d t + zeta / sqrt(1 - zeta^2) sin w_d t), swings
// through overshoots q^n, q = e^{-pi zeta / sqrt(1 - zeta^2)}: 1 + 2 q / (1 - q).
TEST(AdaptationLoop, TotalVariationOfKnownResponses) {
  std::vector<double> first, second;
  const double zeta = 0.2, w = 3.0, wd = w * std::sqrt(1 - zeta * zeta), dt = 1e-4;
  for (int k = 1; k <= 400000; ++k) {
    const double t = k * dt;
    first.push_back(0.7 * (1.0 - std::exp(-t / 1.5)));
    second.push_back(1.0 - std::exp(-zeta * w * t) *
                               (std::cos(wd * t) + zeta / std::sqrt(1 - zeta * zeta) * std::sin(wd * t)));
  }
  EXPECT_NEAR(TotalVariation(first), 0.7, 1e-6);
  const double q = std::exp(-M_PI * zeta / std::sqrt(1 - zeta * zeta));
  EXPECT_NEAR(TotalVariation(second), 1.0 + 2.0 * q / (1.0 - q), 1e-4);
  EXPECT_DOUBLE_EQ(TotalVariation({-0.5}), 0.5) << "the initial jump counts";
  EXPECT_DOUBLE_EQ(TotalVariation({}), 0.0);
}

TEST(AdaptationLoop, TheShippedCranesLoopAtRestMeetsTheSmallGainBoundAndSettles) {
  const auto sc = scenario::LoadScenario(scenario::ScenarioDir() + "/lab-path/compensated.yaml");
  const auto est = scenario::EstimatorFor(sc);
  ASSERT_TRUE(est && est->payload_model());
  auto model = sim::LoadModel(sim::DefaultModelPath(), sc.run.plugin_overrides);
  AdaptationLoopOptions o;
  const auto r = AnalyseAdaptationLoop(model.get(), sc.run, *est, o);
  EXPECT_EQ(r.failure, "");
  EXPECT_NEAR(r.settled_scale, 1.0, 0.01) << "the estimator's own payload: scale 1";
  EXPECT_GT(r.peak_gain, 1e-4) << "the step reached the estimate (else the bound says nothing)";
  EXPECT_LT(r.l1_gain, 0.5);
  EXPECT_TRUE(r.small_gain);
  EXPECT_LT(std::abs(r.dc_gain), 0.05);
  ASSERT_EQ(r.t.size(), r.h.size());
  EXPECT_NEAR(r.t.back(), o.record_s, 0.02);
  // Closed from half the scale: back at the fixed point, the tip settled.
  EXPECT_NEAR(r.check_final_scale, r.settled_scale, 2e-3);
  EXPECT_TRUE(r.check_verdict.ok()) << r.check_verdict.reason;
  EXPECT_GT(r.converged_s, 4.0) << "0.5 of scale at 0.1 per second takes 5 s";
  EXPECT_LT(r.converged_s, 10.0);
  ASSERT_EQ(r.describing.size(), o.df_frequencies.size() * o.df_amplitudes.size());
  EXPECT_LT(r.describing_max.gain, 0.5) << "at " << r.describing_max.omega << " rad/s";
  // Without the adaptation there is no loop to analyse.
  auto off = sc.run;
  off.controller.payload_adaptation = false;
  EXPECT_THROW(AnalyseAdaptationLoop(model.get(), off, *est, o), std::invalid_argument);
}

// The analysis must see the limit cycle the notch removed: with the loops as they were when it was
// found (ki 0, eq. 66's transition 0.001), the dynamic compensator off and no notch, the lab path
// ends in a +-3.4 mm limit cycle at the first mode; the describing function has |N| >= 1 there,
// the notched loop's stays far below.
TEST(AdaptationLoop, TheDescribingFunctionFindsTheLimitCycleTheNotchRemoved) {
  auto sc = scenario::LoadScenario(scenario::ScenarioDir() + "/lab-path/compensated.yaml");
  const auto est = scenario::EstimatorFor(sc);
  ASSERT_TRUE(est && est->payload_model());
  auto& c = sc.run.controller;
  c.ki = {0, 0, 0};
  c.SetTransition(0.001);
  c.dynamic_compensation = false;
  c.payload_notch = false;
  sc.run.duration = 60.0;
  auto model = sim::LoadModel(sim::DefaultModelPath(), sc.run.plugin_overrides);
  const RunResult run = RunLockstep(model.get(), sc.run, &*est, "");
  ASSERT_EQ(run.verdict.verdict, metrics::Verdict::kLimitCycle) << run.verdict.reason;
  const double w = 2.0 * M_PI / run.verdict.period;
  AdaptationLoopOptions o;
  o.df_frequencies = {0.9, 1.0, 1.1};  // about the first mode (eq. 54 at the pose)
  const auto without = AnalyseAdaptationLoop(model.get(), sc.run, *est, o);
  EXPECT_GE(without.describing_max.gain, 1.0);
  EXPECT_NEAR(without.describing_max.omega, w, 0.15 * w) << "where the lockstep run swings";
  c.payload_notch = true;
  const auto with = AnalyseAdaptationLoop(model.get(), sc.run, *est, o);
  EXPECT_LT(with.describing_max.gain, 0.3);
  std::printf(
      "[ figures  ] lab path, old loops, no notch: limit cycle %.2f mm at %.3f rad/s; |N| max %.3f at %.3f rad/s "
      "(a %.4f); with the notch %.3f\n",
      run.verdict.amplitude * 1e3, w, without.describing_max.gain, without.describing_max.omega,
      without.describing_max.amplitude, with.describing_max.gain);
}

}  // namespace
}  // namespace crane::studies
