// crane-deploy: the program for the crane's computer. The controller at
// 100 Hz against the crane on a CAN bus, the replay of a recorded log, and
// the fault-injecting relay; the same code as `crane deploy`, `crane
// replay` and `crane can-proxy`, built without MuJoCo, OpenGL or ffmpeg.
#include <map>

#include "apps/cli_base.h"

int main(int argc, char** argv) {
  using namespace crane::apps;
  CLI::App app{"crane-deploy: the deflection compensator on the crane's computer (no MuJoCo)"};
  app.require_subcommand(1);
  std::map<CLI::App*, Action> actions;
  auto add = [&](const char* name, const char* what, Action (*make)(CLI::App&)) {
    CLI::App* sub = app.add_subcommand(name, what);
    actions[sub] = make(*sub);
  };
  add("deploy", "Run the controller at 100 Hz against a crane on a CAN bus", AddDeploy);
  add("replay", "Run the controller offline on a recorded candump log", AddReplay);
  add("can-proxy", "Test equipment: relay CAN frames between deploy and an ECU, injecting faults", AddCanProxy);
  return RunCli(app, actions, argc, argv, "crane-deploy");
}
