// crane: one CLI, git-style subcommands. Exit codes: 0 success, 1 a check or
// run failed, 2 bad usage or bad input.
#include <fmt/format.h>

#include <cstdio>
#include <map>

#include "apps/cli.h"

namespace crane::apps {

}  // namespace crane::apps

int main(int argc, char** argv) {
  using namespace crane::apps;
  CLI::App app{"crane: a MuJoCo testbed for the HMF 2020K4 flexible loader crane"};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "Show every subcommand's help");
  std::map<CLI::App*, Action> actions;
  auto add = [&](const char* name, const char* what, Action (*make)(CLI::App&)) {
    CLI::App* sub = app.add_subcommand(name, what);
    actions[sub] = make(*sub);
  };
  add("kinematics", "Cylinder positions to joint angles and tip position, or --tip for the inverse", AddKinematics);
  add("model-check", "Measure the MJCF crane against the paper: deflection, eigenfrequency, geometry, hydraulics",
      AddModelCheck);
  add("experiment", "Run one of the paper's experiments with the compensator in lockstep", AddExperiment);
  add("render", "Run an experiment and render the comparison video and plots", AddRender);
  add("stability", "The dynamic compensator's stability margin in k_pL across x_t (linearized, checked in time)",
      AddStability);
  add("adaptation-loop", "The payload adaptation's loop at rest: step response, small-gain bound, closed-loop check",
      AddAdaptationLoop);
  add("batch", "Run every case of a sweep file in parallel (resumable, sliced with --shard)", AddBatch);
  add("batch-merge", "Join the summaries of a sweep's shards", AddBatchMerge);
  add("deploy", "Run the controller at 100 Hz against a crane on a CAN bus", AddDeploy);
  add("ecu-sim", "The virtual crane ECU: the simulated crane answering on a CAN bus", AddEcuSim);
  add("replay", "Run the controller offline on a recorded candump log", AddReplay);
  add("can-proxy", "Test equipment: relay CAN frames between deploy and ecu-sim, injecting faults", AddCanProxy);
  add("calibrate", "The virtual laser-tracker campaign: tip with and without payload over the workspace", AddCalibrate);
  add("train", "Fit the deflection estimator to a campaign and write its weights", AddTrain);
  return RunCli(app, actions, argc, argv, "crane");
}
