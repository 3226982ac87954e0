// crane ecu-sim: the virtual crane ECU answering on a CAN bus (workstation:
// it needs MuJoCo).
#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "apps/bus_cli.h"
#include "apps/cli.h"
#include "ecu/ecu_sim.h"

namespace crane::apps {

Action AddEcuSim(CLI::App& sub) {
  auto o = std::make_shared<Args>();
  Common(sub, *o);
  sub.add_option("--csv", o->csv, "CSV of the laser tracker's tip and the sensors");
  sub.add_flag("--json", o->json, "Print the result as JSON");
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
    if (!r.log_error.empty()) fmt::print(stderr, "crane: ecu-sim: log incomplete: {}\n", r.log_error);
    const int code = r.fault.empty() && r.log_error.empty() ? 0 : 1;
    if (o->json) {
      const nlohmann::ordered_json j = {
          {"cycles", r.cycles},
          {"final_tip_z_m", r.final_tip_z},
          {"rejected_frames", r.rejected_frames},
          {"heartbeat_losses", r.heartbeat_losses},
          {"ended", r.ended},
          {"fault", r.fault.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(r.fault)},
          {"verdict", metrics::VerdictName(r.verdict.verdict)},
          {"verdict_reason", r.verdict.reason},
          {"log_error", r.log_error.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(r.log_error)},
          {"csv", o->csv.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(o->csv)}};
      fmt::print("{}\n", j.dump(2));
      return code;
    }
    fmt::print("ecu-sim: {} cycles; final tip z {:.6f} m; {} frames rejected; {} heartbeat losses; ended: {}; {}\n",
               r.cycles, r.final_tip_z, r.rejected_frames, r.heartbeat_losses, r.ended,
               r.fault.empty() ? "no fault" : "FAULT " + r.fault);
    fmt::print("ecu-sim: verdict {}: {}\n", metrics::VerdictName(r.verdict.verdict), r.verdict.reason);
    return code;
  };
}

}  // namespace crane::apps
