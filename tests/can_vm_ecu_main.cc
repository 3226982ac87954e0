// `crane ecu-sim` alone (apps/ecu_cmd.cc, the same code), for the virtual
// machine of tests/vcan_vm_test.sh: the workstation's crane also links the
// renderer, whose OSMesa brings about 190 MB of libraries (LLVM, ICU, z3)
// that the guest's initramfs would have to hold; this links MuJoCo, fmt and
// yaml-cpp. Usage: can_vm_ecu ecu-sim --can SPEC [--sync] [--scenario FILE] [--csv FILE].
#include <map>

#include "apps/cli.h"

int main(int argc, char** argv) {
  using namespace crane::apps;
  CLI::App app{"can_vm_ecu: the virtual crane ECU (crane ecu-sim) for the vcan test's virtual machine"};
  app.require_subcommand(1);
  std::map<CLI::App*, Action> actions;
  CLI::App* sub = app.add_subcommand("ecu-sim", "The virtual crane ECU: the simulated crane answering on a CAN bus");
  actions[sub] = AddEcuSim(*sub);
  return RunCli(app, actions, argc, argv, "can_vm_ecu");
}
