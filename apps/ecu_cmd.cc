// crane ecu-sim: the virtual crane ECU answering on a CAN bus (workstation:
// it needs MuJoCo).
#include <fmt/format.h>

#include "apps/bus_cli.h"
#include "apps/cli.h"
#include "ecu/ecu_sim.h"

namespace crane::apps {

Action AddEcuSim(CLI::App& sub) {
  auto o = std::make_shared<Args>();
  Common(sub, *o);
  sub.add_option("--csv", o->csv, "CSV of the laser tracker's tip and the sensors");
  return [o]() -> int {
    ecu::EcuSimOptions e;
    e.can = o->can;
    e.scenario = ReadScenario(o->scenario);
    e.time_scale = o->time_scale;
    e.sync = o->sync;
    e.csv = o->csv;
    const auto r = OnBus([&](const std::atomic<int>* stop) {
      e.stop = stop;
      return ecu::RunEcuSim(e);
    });
    fmt::print("ecu-sim: {} cycles; final tip z {:.6f} m; {} frames rejected; {} heartbeat losses; ended: {}; {}\n",
               r.cycles, r.final_tip_z, r.rejected_frames, r.heartbeat_losses, r.ended,
               r.fault.empty() ? "no fault" : "FAULT " + r.fault);
    fmt::print("ecu-sim: verdict {}: {}\n", metrics::VerdictName(r.verdict.verdict), r.verdict.reason);
    if (!r.log_error.empty()) fmt::print(stderr, "crane: ecu-sim: log incomplete: {}\n", r.log_error);
    return r.fault.empty() && r.log_error.empty() ? 0 : 1;
  };
}

}  // namespace crane::apps
