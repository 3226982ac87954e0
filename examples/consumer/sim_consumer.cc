// The simulated crane and the deflection controller in lockstep from an
// installed package (examples/01_lockstep.cc on the installed MJCF, scenario
// and weights): the laboratory path's first seconds with the 581 kg payload.
#include <cstdio>

#include <crane/controller/deflection_controller.h>
#include <crane/scenario/scenario.h>
#include <crane/sim/plant.h>
#include <crane/sim/sim_crane.h>

int main() {
  using namespace crane;
  const scenario::Scenario sc = scenario::LoadScenario(CRANE_SCENARIO);
  const auto estimator = controller::DeflectionEstimator::Load(CRANE_WEIGHTS);
  auto model = sim::LoadModel(CRANE_MJCF);
  auto data = sim::MakeData(model.get());
  const sim::CraneModel crane(model.get());
  sim::PreparePlant(model.get(), data.get(), crane, sc.run);
  sim::SimulatedCrane io(model.get(), data.get(), crane, sc.run);
  controller::DeflectionController ctrl(sc.run.controller, &estimator);
  io.Configure(0.0);
  io.Activate(0.0);
  controller::CraneState state;
  const double ts = 0.01, duration = 2.0;  // [s]
  for (long k = 0; k * ts <= duration + 1e-9; ++k) {
    const double t = k * ts;
    if (io.Read(t, ts, state) != controller::IoStatus::kOk) return std::printf("fault: %s\n", io.fault().c_str()), 1;
    if (k == 0) ctrl.SetPath(scenario::PathFromMeasured(sc.run, state.position));
    io.Write(t, ts, ctrl.Step(state).command);
  }
  io.Shutdown(duration);
  const auto tip = io.TrackerTip();
  std::printf("sim_consumer: after %.1f s in lockstep the tip is at x = %.4f m, z = %.4f m\n", duration, tip.x, tip.z);
  return 0;
}
