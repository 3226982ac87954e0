// Example 1: the simulated crane and the deflection compensator in lockstep
// at 100 Hz: the laboratory path with the 581 kg payload, both compensators
// on, the tip's final height against the unloaded crane's.
#include <cmath>
#include <cstdio>

#include "controller/deflection_controller.h"
#include "scenario/scenario.h"
#include "sim/plant.h"
#include "sim/sim_crane.h"

int main() {
  using namespace crane;
  // 1. The run, as a scenario file describes it (scenarios/lab-path/compensated.yaml).
  const scenario::Scenario sc = scenario::LoadScenario(scenario::ScenarioDir() + "/lab-path/compensated.yaml");
  const auto estimator = controller::DeflectionEstimator::Load(scenario::DefaultWeightsPath());
  // 2. The plant: the MJCF crane with its hydraulic plugins, at rest at the path's start.
  auto model = sim::LoadModel(sim::DefaultModelPath());
  auto data = sim::MakeData(model.get());
  const sim::CraneModel crane(model.get());
  const double unloaded_z = sim::PreparePlant(model.get(), data.get(), crane, sc.run);
  sim::SimulatedCrane io(model.get(), data.get(), crane, sc.run);
  // 3. The controller with its own nominal crane, behind the crane interface.
  controller::DeflectionController ctrl(sc.run.controller, &estimator);
  io.Configure(0.0);
  io.Activate(0.0);
  controller::CraneState state;
  const double ts = controller::kControlPeriod;  // [s]
  for (long k = 0; k * ts <= sc.run.duration + 1e-9; ++k) {
    const double t = k * ts;
    if (io.Read(t, ts, state) != controller::IoStatus::kOk) return std::printf("fault: %s\n", io.fault().c_str()), 1;
    if (k == 0) ctrl.SetPath(scenario::PathFromMeasured(sc.run, state.position));  // from where the crane is
    io.Write(t, ts, ctrl.Step(state).command);
  }
  io.Shutdown(sc.run.duration);
  const double dz = io.TrackerTip().z - unloaded_z;  // [m]
  std::printf("01_lockstep: after %.1f s the tip is %.2f mm above the unloaded crane's static tip at the path's end "
              "(uncompensated: about -57 mm)\n",
              sc.run.duration, 1e3 * dz);
  return std::abs(dz) < 5e-3 ? 0 : 1;
}
