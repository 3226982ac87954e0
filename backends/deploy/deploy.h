// The deployment path: `crane deploy` runs the controller at 100 Hz in
// (scaled) real time against a crane on a CAN transport; `crane ecu-sim` is
// the virtual crane ECU answering on that bus (the MuJoCo crane with its
// hydraulics, paced to the same clock).
#pragma once

#include <atomic>
#include <string>

#include "backends/deploy/realtime.h"
#include "controller/estimator/estimator.h"
#include "sim/scenario.h"

namespace crane::deploy {

struct DeployOptions {
  std::string can;                   // transport spec (backends/can/transport.h)
  sim::Scenario scenario;            // controller blocks, gains, path, duration
  const controller::DeflectionEstimator* estimator = nullptr;
  double time_scale = 1.0;
  std::string csv, candump;          // logs ("" : none)
  const std::atomic<bool>* stop = nullptr;  // SIGINT/SIGTERM
};

struct DeployResult {
  long cycles = 0;
  std::string fault;                 // "" : none
  std::string priority_warning;
  Pacer::Stats timing;
  long rejected_frames = 0;
};

DeployResult RunDeploy(const DeployOptions& o);

struct EcuSimOptions {
  std::string can;
  sim::Scenario scenario;            // payload, start pose, duration, impulses
  double time_scale = 1.0;
  double extra_s = 30.0;             // at most this much simulated beyond the scenario's duration [s]
  double linger_s = 0.5;             // ends this long [s] after the controller's heartbeat stops
  std::string csv;                   // tracker and sensors per cycle ("" : none)
  const std::atomic<bool>* stop = nullptr;
};

struct EcuSimResult {
  long cycles = 0;
  double final_tip_z = 0.0;          // mean over the last 5 s [m]
  long rejected_frames = 0;
  long heartbeat_losses = 0;         // times the valves were neutralized for a missing heartbeat
  std::string fault;
};

EcuSimResult RunEcuSim(const EcuSimOptions& o);

}  // namespace crane::deploy
