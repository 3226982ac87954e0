// Google Benchmark: one mj_step of the crane, and the kinematics the
// compensator calls every 10 ms.
#include <benchmark/benchmark.h>

#include "controller/kinematics/kinematics.h"
#include "controller/kinematics/paper_paths.h"
#include "sim/analysis.h"
#include "sim/model.h"

namespace {
using namespace crane;

void BM_MjStepCrane(benchmark::State& state) {
  auto m = sim::LoadModel(sim::DefaultModelPath());
  auto d = sim::MakeData(m.get());
  const sim::Crane crane(m.get());
  sim::SolveStatic(m.get(), d.get(), crane, kinematics::kLabPathStart);
  sim::HoldWithActuators(m.get(), d.get(), crane);
  for (auto _ : state) {
    mj_step(m.get(), d.get());
    benchmark::DoNotOptimize(d->qpos[0]);
  }
  state.counters["realtime_x"] = benchmark::Counter(
      state.iterations() * m->opt.timestep, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_MjStepCrane);

void BM_ForwardKinematics(benchmark::State& state) {
  const auto& g = kinematics::DefaultGeometry();
  double tm = 0.3;
  for (auto _ : state) {
    benchmark::DoNotOptimize(kinematics::ForwardKinematics(g.dh, tm, -0.4, 3.0));
    tm += 1e-9;
  }
}
BENCHMARK(BM_ForwardKinematics);

void BM_InverseKinematics(benchmark::State& state) {
  const auto& g = kinematics::DefaultGeometry();
  const auto tip = kinematics::ForwardKinematics(g.dh, 0.3, -0.4, 3.0);
  double x = tip.x;
  for (auto _ : state) {
    benchmark::DoNotOptimize(kinematics::InverseKinematics(g.dh, {x, tip.z}, 3.0));
    x += 1e-9;
  }
}
BENCHMARK(BM_InverseKinematics);

void BM_ActuatorKinematics(benchmark::State& state) {
  const auto& g = kinematics::DefaultGeometry();
  double xm = 0.4;
  for (auto _ : state) {
    benchmark::DoNotOptimize(kinematics::CylindersToJoints(g, {xm, 0.6, 3.0}));
    xm += 1e-9;
  }
}
BENCHMARK(BM_ActuatorKinematics);

// Arg 0: Table 4's polynomials (eq. 29); arg 1: the exact inverse of eq. 28.
void BM_InverseActuatorKinematics(benchmark::State& state) {
  const auto& g = kinematics::DefaultGeometry();
  const auto method = state.range(0) == 0 ? kinematics::InverseMethod::kPolynomial : kinematics::InverseMethod::kExact;
  state.SetLabel(state.range(0) == 0 ? "polynomial" : "exact");
  double t = 0.3;
  for (auto _ : state) {
    benchmark::DoNotOptimize(kinematics::JointsToCylinders(g, {t, -0.4, 3.0}, method));
    t += 1e-9;
  }
}
BENCHMARK(BM_InverseActuatorKinematics)->Arg(0)->Arg(1);

}  // namespace

BENCHMARK_MAIN();
