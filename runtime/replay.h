// crane replay: the controller run offline on a recorded candump log. The
// crane's frames are fed in by their timestamps (integer microseconds) to the
// same CAN backend the deployment uses (through a transport that plays the
// log), the controller steps at 100 Hz of the log's time with the
// deployment's checks (sensor timeout, the sync mode's wait, the tracking
// watchdog, the start pose, in real time the pacer's stall bound on the
// stamps of each cycle's start), and what it would have commanded is written to
// a CSV. A crane deploy log (deploy_log.h) is replayed to the controller's
// last cycle, in the mode its header names, and its end line is compared
// with the replay's own end (docs/can.md, "Replay").
#pragma once

#include <string>

#include "controller/estimator/estimator.h"
#include "scenario/scenario.h"

namespace crane::runtime {

struct ReplayResult {
  long cycles = 0, frames = 0;
  double end_time = 0;        // the last replayed cycle [s of log time]
  std::string fault;          // "t = X s: cause" ("" : none)
  bool fault_from_log = false;  // the replay did not find it: the deployment's (a fault no frame shows)
  std::string refused;        // the start pose is out of the scenario's tolerance (nothing was driven)
  std::string stopped_by;     // the deployment's end line names a signal ("SIGINT at t = 1.23 s")
  std::string logged_end;     // the deployment's end line ("" : a log without one)
  bool same_end = false;      // the replay ended as the deployment's end line says
  std::string cut;  // "FILE:LINE: why" when the log is cut (a crashed run's): replayed to its last complete cycle
};

// Throws InputError (exit code 2) naming the log's file and line for a malformed log:
// a line that is not candump's format (timestamps digits only, at most a microsecond's
// resolution; identifiers at most 29 bits; 0-8 data bytes in hex), a timestamp going
// backwards or jumping more than 5 s, a log longer than 3600 s, a bad crane deploy
// header; a directory is named as one; `csv` the log itself (or its .tmp). CRLF reads
// like LF. Nothing is written then. A log cut by a crash (its last line without an end,
// no end line, a dropped-records marker) is not refused: it is replayed up to its last
// complete cycle, and `cut` says where.
ReplayResult Replay(const std::string& log, const scenario::Scenario& scenario,
                    const controller::DeflectionEstimator* estimator, const std::string& csv);

}  // namespace crane::runtime
