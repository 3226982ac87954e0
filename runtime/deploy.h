// The deployment path: `crane deploy` runs the controller at 100 Hz in
// (scaled) real time, or in the synchronous mode, against a crane on a CAN
// transport (the virtual crane ECU that answers in tests is ecu/ecu_sim.h).
#pragma once

#include <atomic>
#include <functional>
#include <string>

#include "backends/can/can_crane.h"
#include "core/pacer.h"
#include "controller/estimator/estimator.h"
#include "metrics/verdict.h"
#include "scenario/scenario.h"

namespace crane::runtime {

struct DeployOptions {
  std::string can;                   // transport spec (backends/can/transport.h)
  scenario::Scenario scenario;            // controller blocks, gains, path, duration, deploy safety bounds
  const controller::DeflectionEstimator* estimator = nullptr;
  double time_scale = 1.0;           // real-time mode: cycles per wall second over 100
  bool sync = false;                 // synchronous mode (can_crane.h): no pacing, one ECU step per cycle
  bool lock_memory = false;          // mlockall before the loop
  int cpu = -1;                      // pin the loop's thread to this CPU (-1: no)
  double connect_timeout_s = 10.0;   // start-up handshake bound [s of wall time]
  double sync_timeout_s = 5.0;       // sync mode: a cycle's sensor set must come within this [s of wall time]
  std::string csv, candump;          // logs ("" : none)
  // The signal that asks to stop (its number, 0: none): every wait looks at it at least every 10 ms.
  const std::atomic<int>* stop = nullptr;
  // How many such signals have come: one more during the logs' final flush cuts the flush short.
  const std::atomic<int>* signals = nullptr;
  std::function<void(const std::string&)> say;  // progress and faults, the moment they happen
  std::function<void(bool entering)> loop_hook;  // tests: called as the cyclic loop starts and ends
  // Tests only (no option of the programs): the rings' capacity in records (0: 60 s of the loop), and
  // writers that take nothing from them until the run ends (a disk stalled for the whole run).
  size_t test_log_ring = 0;
  bool test_hold_log_writers = false;
};

struct DeployResult {
  long cycles = 0;
  double stop_time = 0.0;            // controller time of the final neutral frames [s]
  std::string fault;                 // "" : none (the connect failure included)
  std::string refused;               // the start pose is out of tolerance: nothing moved (exit 2)
  std::string stopped_by;            // "SIGINT", "SIGTERM", "SIGHUP" or ""
  std::string priority_warning;
  core::Pacer::Stats timing;
  long rejected_frames = 0;
  long frames_heard = 0;             // every frame received, the handshake's included
  long log_dropped = 0;              // log records the rings had no room for (a stalled disk; exit 1)
  long log_not_written = 0;          // records a signal during the final flush left out (exit 1)
  std::string log_error;             // a log the system would not write (path and reason; exit 1)
  // How the run ended, judged on the tip from the measured cylinder positions through the
  // controller's nominal kinematics (the flexible joint's deflection is not measured on the
  // crane): faulted, not_settled when stopped by a signal, else metrics::Judge's verdict.
  metrics::RunVerdict verdict;
};

// The CAN layer's checks from the deploy configuration (a scenario's deploy block): the cylinders'
// plausible position ranges; the sensor timeout and the pressure range are the CAN layer's own.
can::SafetyConfig CanSafety(const scenario::DeploySafety& deploy);

// Throws InputError (exit 2) for a configuration whose derived bounds are out of range
// (the duration's cycle count, the time scale's wall period, the waits), before anything opens.
DeployResult RunDeploy(const DeployOptions& o);

// crane deploy's exit code for a run that started or failed to connect (a refused start is exit 2,
// the caller's): 0 only with no fault, no signal and complete logs, else 1.
int ExitCode(const DeployResult& r);

// "SIGINT", "SIGTERM", "SIGHUP", else "signal N".
std::string SignalName(int signal);
}  // namespace crane::runtime
