// What the bus subcommands share (crane deploy, replay, can-proxy here;
// crane ecu-sim in the workstation CLI): options, the scenario and the
// estimator a run needs, signals that end a session cleanly. No MuJoCo.
#pragma once

#include <atomic>
#include <optional>
#include <string>

#include "apps/cli_base.h"
#include "backends/can/transport.h"
#include "controller/estimator/estimator.h"
#include "scenario/scenario.h"

namespace crane::apps {

struct Args {
  std::string can, scenario, weights, csv, candump, log, out = "replay.csv";
  double time_scale = 1.0, connect_timeout = 10.0, sync_timeout = 5.0;
  bool sync = false, mlock = false, json = false;
  int cpu = -1;
};

// --can, --scenario, --time-scale, --sync.
void Common(CLI::App& sub, Args& a);
// Progress and faults on stderr, the moment they happen.
void Say(const std::string& s);
// The scenario given, or the laboratory path's compensated run; InputError if bad.
scenario::Scenario ReadScenario(const std::string& given);
// The estimator: scenario::EstimatorFor (--weights, else the scenario's, else the project's).
using scenario::EstimatorFor;
// SIGINT, SIGTERM and SIGHUP set the returned flag (to the signal's number).
const std::atomic<int>* StopOnSignals();
// How many of those signals have come.
const std::atomic<int>* SignalCount();

// Runs a bus session that SIGINT/SIGTERM end cleanly; a bus that cannot be
// opened is bad input (exit code 2).
template <class Run>
auto OnBus(Run run) {
  const std::atomic<int>* stop = StopOnSignals();
  try {
    return run(stop);
  } catch (const can::TransportError& e) {
    throw InputError(e.what());
  }
}

}  // namespace crane::apps
