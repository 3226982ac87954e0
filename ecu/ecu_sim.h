// The virtual crane ECU (`crane ecu-sim`): the MuJoCo crane with its
// hydraulics, built from the scenario exactly as the lockstep run builds it
// (sim::PreparePlant), answering on a CAN transport as the real crane's ECU
// would: sensor and status messages out, valve commands and the controller's
// heartbeat in (docs/can.md). Workstation code: it needs MuJoCo.
#pragma once

#include <atomic>
#include <string>

#include "metrics/verdict.h"
#include "scenario/scenario.h"

namespace crane::ecu {

struct EcuSimOptions {
  std::string can;
  scenario::Scenario scenario;            // payload, start pose, duration, impulses, model overrides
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
  double final_tip_z = 0.0;          // mean over the last verdict.window (5 s) [m]
  long rejected_frames = 0;
  long heartbeat_losses = 0;         // times the valves were neutralized for a missing heartbeat
  std::string ended;                 // why it ended
  std::string fault;
  std::string log_error;             // the CSV the system would not write (path and reason; exit 1)
  // The run's verdict on the tracker's tip (metrics/verdict.h, the scenario's criteria):
  // faulted for a plant fault, else metrics::Judge's.
  metrics::RunVerdict verdict;
};

EcuSimResult RunEcuSim(const EcuSimOptions& o);

}  // namespace crane::ecu
