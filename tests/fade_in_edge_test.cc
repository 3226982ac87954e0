// The static compensation's fade-in teaches the valves' edges only in its second half, as its
// reference slows (controller.deadband_fade_in_rate, not in the paper), on the simulated crane: with
// Table 6's valves the knuckle lags its first half by up to 0.29 mm at 700 kg, and a crane without the
// dynamic compensator and with eq. 66's sharp transition (0.001) goes into a limit cycle on a belief
// 0.2% wider than its valves (sweeps/configurations.yaml's case-0856, ideal transducers).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "controller/estimator/estimator.h"
#include "scenario/scenario.h"
#include "sim/model.h"
#include "studies/lockstep.h"

namespace crane::studies {
namespace {

RunSpec SharpValveWithoutDamping() {
  RunSpec s;
  s.name = "sharp";
  s.payload_kg = 700.0;
  s.from = {0.395, 0.6151, 4.168};  // the laboratory path, as scenarios/configurations/base.yaml
  s.to = {0.4869, 0.6161, 2.015};
  s.path_start = 0.5;
  s.speed_fraction = 0.75;
  s.duration = 80.0;
  s.impulses = {Impulse{25.0, 0.1, 4000.0}};
  s.controller.static_compensation = true;
  s.controller.dynamic_compensation = false;
  s.controller.SetTransition(0.001);
  return s;
}

double LargestWidening(const RunResult& r) {
  const auto& edge = Column(r, "edge_scale");
  double most = 0.0;
  for (double x : edge) most = std::max(most, std::abs(x));
  return most;
}

TEST(FadeInEdges, TableSixsValvesTeachNothingInTheFadeInAndTheSharpValveSettles) {
  const auto model = sim::LoadModel(sim::DefaultModelPath(), {});
  const auto estimator = controller::DeflectionEstimator::Load(scenario::DefaultWeightsPath());
  const RunSpec shipped = SharpValveWithoutDamping();
  RunSpec whole = shipped;  // the whole fade-in teaching
  whole.controller.deadband_fade_in_from = 0.0;
  RunSpec wider = shipped;  // nothing learned, a belief 0.2% wider than the valves
  wider.controller.deadband_adaptation_rate = wider.controller.deadband_fade_in_rate = {0.0, 0.0, 0.0};
  wider.controller.deadband_scale = 1.002;
  const auto a = RunLockstep(model.get(), shipped, &estimator, "");
  const auto b = RunLockstep(model.get(), whole, &estimator, "");
  const auto c = RunLockstep(model.get(), wider, &estimator, "");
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
