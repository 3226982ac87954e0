// The static compensation's fade-in teaches the valves' edges only in its second half, as its
// reference slows (controller.deadband_fade_in_rate, not in the paper), on the simulated crane: with
// Table 6's valves the knuckle lags its first half by up to 0.29 mm at 700 kg, and a crane without the
// dynamic compensator and with eq. 66's sharp transition (0.001) goes into a limit cycle on a belief
// 0.2% wider than its valves (sweeps/configurations.yaml's case-0856, ideal transducers).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "scenario/scenario.h"
#include "sim/model.h"
#include "studies/lockstep.h"

namespace crane::studies {
namespace {

// sweeps/configurations.yaml's base (the laboratory path, the impulse at 25 s) at 700 kg without the
// dynamic compensator, eq. 66's transition sharp.
scenario::Scenario SharpValveWithoutDamping() {
  auto sc = scenario::LoadScenario(scenario::ScenarioDir() + "/configurations/base.yaml");
  sc.run.payload_kg = 700.0;
  sc.run.controller.dynamic_compensation = false;
  sc.run.controller.SetTransition(0.001);
  return sc;
}

double LargestWidening(const RunResult& r) {
  const auto& edge = Column(r, "edge_scale");
  double most = 0.0;
  for (double x : edge) most = std::max(most, std::abs(x));
  return most;
}

TEST(FadeInEdges, TableSixsValvesTeachNothingInTheFadeInAndTheSharpValveSettles) {
  const auto sc = SharpValveWithoutDamping();
  ASSERT_TRUE(sc.run.controller.static_compensation);
  const auto estimator = scenario::EstimatorFor(sc);
  ASSERT_TRUE(estimator);
  const auto model = sim::LoadModel(sim::DefaultModelPath(), sc.run.plugin_overrides);
  const RunSpec& shipped = sc.run;
  RunSpec whole = shipped;  // the whole fade-in teaching
  whole.controller.deadband_fade_in_from = 0.0;
  RunSpec wider = shipped;  // nothing learned, a belief 0.2% wider than the valves
  wider.controller.deadband_adaptation_rate = wider.controller.deadband_fade_in_rate = {0.0, 0.0, 0.0};
  wider.controller.deadband_scale = 1.002;
  const auto a = RunLockstep(model.get(), shipped, &*estimator, "");
  const auto b = RunLockstep(model.get(), whole, &*estimator, "");
  const auto c = RunLockstep(model.get(), wider, &*estimator, "");
  std::printf("[ figures  ] 700 kg, no dynamic compensator, transition 0.001: widening %.4f, %s; with the "
              "whole fade-in teaching %.4f, %s; believed 1.002 x Table 6: %s\n",
              LargestWidening(a), metrics::VerdictName(a.verdict.verdict), LargestWidening(b),
              metrics::VerdictName(b.verdict.verdict), metrics::VerdictName(c.verdict.verdict));
  EXPECT_EQ(LargestWidening(a), 0.0);
  EXPECT_TRUE(a.verdict.ok()) << a.verdict.reason;
  EXPECT_GT(LargestWidening(b), 0.001) << "the first half's lag";
  EXPECT_EQ(c.verdict.verdict, metrics::Verdict::kLimitCycle) << c.verdict.reason;
}

}  // namespace
}  // namespace crane::studies
