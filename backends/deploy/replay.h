// crane replay: the controller run offline on a recorded candump log. The
// crane's frames are fed in by their timestamps to the same CAN backend the
// deployment uses (through a transport that plays the log), the controller
// steps at 100 Hz of the log's time, and what it would have commanded is
// written to a CSV.
#pragma once

#include <string>

#include "controller/estimator/estimator.h"
#include "scenario/scenario.h"

namespace crane::deploy {

struct ReplayResult {
  long cycles = 0, frames = 0;
  std::string fault;
};

// Throws InputError (exit code 2) naming the log's file and line for a malformed log:
// a line that is not candump's format (timestamps digits only; identifiers
// at most 29 bits; 0-8 data bytes in hex), a timestamp going backwards or
// jumping more than 5 s, a log longer than 3600 s, a line without its end
// (truncated); a directory is named as one. CRLF reads like LF. Nothing is
// written then.
ReplayResult Replay(const std::string& log, const scenario::Scenario& scenario,
                    const controller::DeflectionEstimator* estimator, const std::string& csv);

}  // namespace crane::deploy
