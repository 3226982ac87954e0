// crane replay: the controller run offline on a recorded candump log. The
// crane's frames are fed in by their timestamps to the same CAN backend the
// deployment uses (through a transport that plays the log), the controller
// steps at 100 Hz of the log's time, and what it would have commanded is
// written to a CSV.
#pragma once

#include <string>

#include "controller/estimator/estimator.h"
#include "sim/scenario.h"

namespace crane::deploy {

struct ReplayResult {
  long cycles = 0, frames = 0;
  std::string fault;
};

// Throws sim::ModelError naming the log's file and line for a malformed log.
ReplayResult Replay(const std::string& log, const sim::Scenario& scenario,
                    const controller::DeflectionEstimator* estimator, const std::string& csv);

}  // namespace crane::deploy
