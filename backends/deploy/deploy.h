// The deployment path: `crane deploy` runs the controller at 100 Hz in
// (scaled) real time, or in the synchronous mode, against a crane on a CAN
// transport; `crane ecu-sim` is the virtual crane ECU answering on that bus
// (the MuJoCo crane with its hydraulics, built from the scenario exactly as
// the lockstep run builds it).
#pragma once

#include <atomic>
#include <functional>
#include <string>

#include "backends/deploy/realtime.h"
#include "controller/estimator/estimator.h"
#include "sim/scenario.h"

namespace crane::deploy {

struct DeployOptions {
  std::string can;                   // transport spec (backends/can/transport.h)
  sim::Scenario scenario;            // controller blocks, gains, path, duration, deploy safety bounds
  const controller::DeflectionEstimator* estimator = nullptr;
  double time_scale = 1.0;           // real-time mode: cycles per wall second over 100
  bool sync = false;                 // synchronous mode (can_crane.h): no pacing, one ECU step per cycle
  bool lock_memory = false;          // mlockall before the loop
  int cpu = -1;                      // pin the loop's thread to this CPU (-1: no)
  double connect_timeout_s = 10.0;   // start-up handshake bound [s of wall time]
  double sync_timeout_s = 5.0;       // sync mode: a cycle's sensor set must come within this [s of wall time]
  std::string csv, candump;          // logs ("" : none)
  const std::atomic<int>* stop = nullptr;  // the signal that asks to stop (0: none)
  std::function<void(const std::string&)> say;  // progress and faults, the moment they happen
  std::function<void(bool entering)> loop_hook;  // tests: called as the cyclic loop starts and ends
};

struct DeployResult {
  long cycles = 0;
  double stop_time = 0.0;            // controller time of the final neutral frames [s]
  std::string fault;                 // "" : none (the connect failure included)
  std::string refused;               // the start pose is out of tolerance: nothing moved (exit 2)
  std::string stopped_by;            // "SIGINT", "SIGTERM" or ""
  std::string priority_warning;
  Pacer::Stats timing;
  long rejected_frames = 0;
  long log_dropped = 0;              // log records the rings had no room for (a stalled disk)
};

DeployResult RunDeploy(const DeployOptions& o);

struct EcuSimOptions {
  std::string can;
  sim::Scenario scenario;            // payload, start pose, duration, impulses, model overrides
  double time_scale = 1.0;
  bool sync = false;                 // one 10 ms step per Running heartbeat of the matching cycle
  double extra_s = 30.0;             // at most this much simulated beyond the scenario's duration [s]
  double linger_s = 0.5;             // real time: ends this long [s] after the controller's heartbeat stops
  double wait_s = 60.0;              // sync: the longest wait for a controller frame [s of wall time]
  std::string csv;                   // tracker and sensors per cycle ("" : none)
  const std::atomic<int>* stop = nullptr;
};

struct EcuSimResult {
  long cycles = 0;
  double final_tip_z = 0.0;          // mean over the last 5 s [m]
  long rejected_frames = 0;
  long heartbeat_losses = 0;         // times the valves were neutralized for a missing heartbeat
  std::string ended;                 // why it ended
  std::string fault;
};

EcuSimResult RunEcuSim(const EcuSimOptions& o);

}  // namespace crane::deploy
