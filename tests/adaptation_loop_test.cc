// The payload adaptation's loop analysis (studies/adaptation_loop.h): the l1 bound computed right on
// responses whose total variation is known, and the shipped crane's loop at rest.
#include <gtest/gtest.h>

#include <cmath>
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
    second.push_back(1.0 - std::exp(-zeta * w * t) * (std::cos(wd * t) + zeta / std::sqrt(1 - zeta * zeta) * std::sin(wd * t)));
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
  // Without the adaptation there is no loop to analyse.
  auto off = sc.run;
  off.controller.payload_adaptation = false;
  EXPECT_THROW(AnalyseAdaptationLoop(model.get(), off, *est, o), std::invalid_argument);
}

}  // namespace
}  // namespace crane::studies
