// crane: one CLI, git-style subcommands. Exit codes: 0 success, 1 a check or
// run failed, 2 bad usage or bad input.
#include <fmt/format.h>

#include <cstdio>
#include <map>

#include <mujoco/mujoco.h>

#include "apps/cli.h"
#include "git_commit.h"  // generated at every build (cmake/GitCommit.cmake)

namespace crane::apps {

}  // namespace crane::apps

int main(int argc, char** argv) {
  using namespace crane::apps;
  CLI::App app{"crane: a MuJoCo testbed for the HMF 2020K4 flexible loader crane"};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "Show every subcommand's help");
  // MuJoCo's version is the library's this process runs with, not the headers'.
  app.set_version_flag("--version", fmt::format("crane {} (commit {}), MuJoCo {}", CRANE_VERSION, CRANE_GIT_COMMIT,
                                                 mj_versionString()),
                       "Show the project's version and commit and MuJoCo's version");
  std::map<CLI::App*, Action> actions;
  auto add = [&](const char* name, const char* what, Action (*make)(CLI::App&)) {
    CLI::App* sub = app.add_subcommand(name, what);
    actions[sub] = make(*sub);
  };
  add("kinematics", "Cylinder positions to joint angles and tip position, or --tip for the inverse", AddKinematics);
  add("model-check", "Measure the MJCF crane against the paper: deflection, eigenfrequency, geometry, hydraulics",
      AddModelCheck);
  add("run", "Run a scenario file with its reference runs: summary, CSVs, plots, verdict", AddRun);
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
  CLI::App* completion =
      app.add_subcommand("completion", "Print the bash completion script (generated from these options)");
  actions[completion] = [&app] {
    fmt::print("{}", BashCompletion(app, "crane"));
    return 0;
  };
  return RunCli(app, actions, argc, argv, "crane");
}
