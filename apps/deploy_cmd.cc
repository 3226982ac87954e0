// crane deploy, crane replay, crane can-proxy: the controller against a crane
// on a CAN bus, offline on a log, and the test relay between them. No MuJoCo:
// the target's crane-deploy has these too.
#include <fmt/format.h>

#include <atomic>
#include <csignal>
#include <nlohmann/json.hpp>

#include "apps/bus_cli.h"
#include "backends/can/fault_proxy.h"
#include "backends/can/transport.h"
#include "runtime/deploy.h"
#include "runtime/replay.h"
#include "scenario/scenario.h"

namespace crane::apps {

namespace {
std::atomic<int> g_stop{0}, g_signals{0};  // lock-free: safe to store from a handler
void OnSignal(int s) {
  g_stop = s;
  ++g_signals;
}
}  // namespace

const std::atomic<int>* StopOnSignals() {
  // SIGHUP too: an ssh session that drops must stop the crane like Ctrl-C does.
  for (const int s : {SIGINT, SIGTERM, SIGHUP}) std::signal(s, OnSignal);
  return &g_stop;
}

const std::atomic<int>* SignalCount() { return &g_signals; }

void Say(const std::string& s) {
  fmt::print(stderr, "{}\n", s);
  std::fflush(stderr);
}

// "" as null: a field that is not there (no fault, no signal) reads as such in the JSON.
nlohmann::ordered_json TextOrNull(const std::string& s) {
  return s.empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(s);
}

// crane deploy --json: what the text lines say, one object on stdout (warnings stay on stderr).
nlohmann::ordered_json DeployJson(const runtime::DeployResult& r, const Args& a) {
  nlohmann::ordered_json j;
  j["cycles"] = r.cycles;
  j["mode"] = a.sync ? "sync" : "realtime";
  j["time_scale"] = a.time_scale;
  if (!a.sync && r.cycles > 0) {
    j["period_ms"] = {{"p50", r.timing.p50 * 1e3}, {"p99", r.timing.p99 * 1e3}, {"max", r.timing.max * 1e3},
                      {"jitter_p99", r.timing.jitter_p99 * 1e3}};
    j["overruns"] = r.timing.overruns;
  }
  j["frames_heard"] = r.frames_heard;
  j["rejected_frames"] = r.rejected_frames;
  j["fault"] = TextOrNull(r.fault);
  j["stopped_by"] = TextOrNull(r.stopped_by);
  j["stop_time_s"] = r.stop_time;
  j["verdict"] = r.cycles > 0 ? nlohmann::ordered_json{{"verdict", metrics::VerdictName(r.verdict.verdict)},
                                                       {"reason", r.verdict.reason}}
                              : nlohmann::ordered_json();
  j["log"] = {{"dropped", r.log_dropped}, {"not_written", r.log_not_written}, {"error", TextOrNull(r.log_error)}};
  j["exit_code"] = runtime::ExitCode(r);
  return j;
}

// crane replay --json.
nlohmann::ordered_json ReplayJson(const runtime::ReplayResult& r, const Args& a, int exit_code) {
  nlohmann::ordered_json j;
  j["log"] = a.log;
  j["cycles"] = r.cycles;
  j["frames"] = r.frames;
  j["end_time_s"] = r.end_time;
  j["fault"] = TextOrNull(r.fault);
  j["fault_from_log"] = r.fault_from_log;
  j["refused"] = TextOrNull(r.refused);
  j["stopped_by"] = TextOrNull(r.stopped_by);
  j["logged_end"] = TextOrNull(r.logged_end);
  j["same_end"] = r.logged_end.empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(r.same_end);
  j["cut"] = TextOrNull(r.cut);
  j["csv"] = a.out;
  j["exit_code"] = exit_code;
  return j;
}

// The scenario given, or the laboratory path's compensated run.
scenario::Scenario ReadScenario(const std::string& given) {
  const std::string path = given.empty() ? scenario::ScenarioDir() + "/lab-path/compensated.yaml" : given;
  return scenario::LoadScenario(path);  // a bad one: InputError, bad input (exit 2)
}

void Common(CLI::App& sub, Args& a) {
  sub.add_option("--can", a.can, "CAN interface (can0, vcan0) or udp:LOCAL_PORT:REMOTE_PORT on loopback")->required();
  sub.add_option("--scenario", a.scenario, "Scenario file (default: scenarios/lab-path/compensated.yaml)");
  sub.add_option("--time-scale", a.time_scale, "Cycles per wall second over 100 [-] (tests: 4 runs 400 Hz)")
      ->capture_default_str()
      ->check(CLI::Range(0.01, 100.0));
  sub.add_flag("--sync", a.sync,
               "Synchronous mode: the ECU steps one 10 ms period per command set and the controller waits for each "
               "sensor set (deterministic; no pacing). Both sides must use it");
}

Action AddDeploy(CLI::App& sub) {
  auto o = std::make_shared<Args>();
  Common(sub, *o);
  sub.add_option("--weights", o->weights, "Estimator weights (default: the scenario's)");
  sub.add_option("--csv", o->csv, "CSV of the controller's signals");
  sub.add_option("--candump", o->candump, "Every frame sent and received, in candump's log format");
  sub.add_option("--connect-timeout", o->connect_timeout,
                 "How long to wait for the crane ECU's status and sensor frames before the clock starts [s]")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 3600.0));
  sub.add_option("--sync-timeout", o->sync_timeout, "Synchronous mode: the longest wait for a cycle's sensor set [s]")
      ->capture_default_str()
      ->check(CLI::Range(0.01, 3600.0));
  sub.add_flag("--mlockall", o->mlock, "Lock the process's memory (no page faults in the loop)");
  sub.add_option("--cpu", o->cpu, "Pin the control loop to this CPU")->check(CLI::Range(0, 1023));
  sub.add_flag("--json", o->json, "Print the result as JSON");
  return [o]() -> int {
    runtime::DeployOptions d;
    d.sync_timeout_s = o->sync_timeout;
    d.lock_memory = o->mlock;
    d.cpu = o->cpu;
    d.can = o->can;
    d.scenario = ReadScenario(o->scenario);
    d.time_scale = o->time_scale;
    d.sync = o->sync;
    d.connect_timeout_s = o->connect_timeout;
    d.csv = o->csv;
    d.candump = o->candump;
    d.say = Say;
    const auto est = EstimatorFor(d.scenario, o->weights);
    if (est) d.estimator = &*est;
    const auto r = OnBus([&](const std::atomic<int>* stop) {
      d.stop = stop;
      d.signals = SignalCount();
      return runtime::RunDeploy(d);
    });
    if (!r.priority_warning.empty()) fmt::print(stderr, "crane: deploy: warning: {}\n", r.priority_warning);
    if (r.log_dropped > 0) {
      fmt::print(stderr,
                 "crane: deploy: log incomplete: {} records dropped (the disk did not keep up; marked in the logs)\n",
                 r.log_dropped);
    }
    if (r.log_not_written > 0) {
      fmt::print(stderr, "crane: deploy: log incomplete: {} records not written (a signal cut the final flush)\n",
                 r.log_not_written);
    }
    if (!r.log_error.empty()) fmt::print(stderr, "crane: deploy: log incomplete: {}\n", r.log_error);
    if (!r.refused.empty())
      throw InputError(fmt::format("deploy: {}: not started: {}",
                                   o->scenario.empty() ? "the default scenario" : o->scenario, r.refused));
    if (o->json) {
      fmt::print("{}\n", DeployJson(r, *o).dump(2));
      return runtime::ExitCode(r);
    }
    const std::string outcome = !r.fault.empty() ? "FAULT " + r.fault
                                : !r.stopped_by.empty()
                                    ? fmt::format("stopped by {} at t = {:.2f} s", r.stopped_by, r.stop_time)
                                    : std::string("no fault");
    if (r.cycles == 0) {
      fmt::print("deploy: not started; {}\n", outcome);
    } else if (o->sync) {
      fmt::print("deploy: {} cycles, synchronous; {} frames rejected; {}\n", r.cycles, r.rejected_frames, outcome);
    } else {
      fmt::print("deploy: {} cycles at {}x; period p50 {:.3f} ms, p99 {:.3f} ms, max {:.3f} ms, jitter p99 {:.3f} ms, "
                 "{} overruns; {} frames rejected; {}\n",
                 r.cycles, o->time_scale, r.timing.p50 * 1e3, r.timing.p99 * 1e3, r.timing.max * 1e3,
                 r.timing.jitter_p99 * 1e3, r.timing.overruns, r.rejected_frames, outcome);
    }
    if (r.cycles > 0) fmt::print("deploy: verdict {}: {}\n", metrics::VerdictName(r.verdict.verdict), r.verdict.reason);
    return runtime::ExitCode(r);
  };
}

Action AddReplay(CLI::App& sub) {
  auto o = std::make_shared<Args>();
  sub.add_option("log", o->log, "A candump log (crane deploy --candump, or a real bus's)")->required();
  sub.add_option("--scenario", o->scenario,
                 "Scenario file of the controller (default: scenarios/lab-path/compensated.yaml)");
  sub.add_option("--weights", o->weights, "Estimator weights (default: the scenario's)");
  sub.add_option("--csv", o->out, "CSV of what the controller would have commanded")->capture_default_str();
  DeprecatedOption(sub, "--out", "--csv", o->out);
  sub.add_flag("--json", o->json, "Print the result as JSON");
  return [o]() -> int {
    const scenario::Scenario sc = ReadScenario(o->scenario);
    const auto est = EstimatorFor(sc, o->weights);
    const auto r = runtime::Replay(o->log, sc, est ? &*est : nullptr, o->out);
    // 1: the replayed run faulted, was refused or stopped (a check failed); 3: a cut log replayed to its cut.
    const int code = !r.fault.empty() || !r.refused.empty() || !r.stopped_by.empty() ? 1 : r.cut.empty() ? 0 : 3;
    if (o->json) {
      fmt::print("{}\n", ReplayJson(r, *o, code).dump(2));
      return code;
    }
    const std::string end =
        !r.refused.empty() ? "refused: " + r.refused
        : !r.fault.empty()
            ? fmt::format("FAULT {} ({})", r.fault,
                          r.fault_from_log ? "as the deployment logged it: no frame shows it" : "found by the replay")
        : !r.stopped_by.empty() ? "stopped by " + r.stopped_by + " (as the deployment logged it)"
                                : std::string("no fault");
    fmt::print("replay: {} cycles from {} (to t = {:.2f} s); {}\n", r.cycles, o->log, r.end_time, end);
    if (!r.logged_end.empty()) {
      fmt::print("replay: the deployment's end: {}; the replay ends {}\n", r.logged_end,
                 r.same_end ? "the same" : "differently");
    }
    if (!r.cut.empty())
      fmt::print("replay: the log is cut: {}; replayed up to its last complete cycle, t = {:.2f} s\n", r.cut,
                 r.end_time);
    fmt::print("wrote {}\n", o->out);
    return code;
  };
}

Action AddCanProxy(CLI::App& sub) {
  struct ProxyArgs {
    std::string controller, ecu;
    std::vector<std::string> inject;
    double rate[4] = {0, 0, 0, 0};
    double delay_ms = 50.0, idle = 30.0;
    uint64_t seed = 1;
    bool json = false;
  };
  auto o = std::make_shared<ProxyArgs>();
  sub.add_option("--controller", o->controller, "Transport facing the controller: udp:LOCAL:CONTROLLER_PORT")
      ->required();
  sub.add_option("--ecu", o->ecu, "Transport facing the crane ECU: udp:LOCAL:ECU_PORT")->required();
  sub.add_option("--inject", o->inject,
                 "KIND@N (the N-th frame toward the controller) or KIND@ecu:N (toward the ECU); KIND is drop, delay, "
                 "duplicate or corrupt, or bus-off or error-passive (an error frame before the N-th frame toward the "
                 "controller). Repeatable");
  const char* kinds[4] = {"--drop", "--delay", "--duplicate", "--corrupt"};
  for (int i = 0; i < 4; ++i) {
    sub.add_option(kinds[i], o->rate[i], "Random: probability per frame, both directions [-]")
        ->check(CLI::Range(0.0, 1.0));
  }
  sub.add_option("--seed", o->seed, "Seed of the random schedule")->capture_default_str();
  sub.add_option("--delay-ms", o->delay_ms, "How long a delayed frame is held [ms]")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 10000.0));
  sub.add_option("--idle", o->idle, "End after this long without a frame [s]")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 3600.0));
  sub.add_flag("--json", o->json, "Print the counts as JSON");
  return [o]() -> int {
    can::ProxyOptions p;
    p.controller_side = o->controller;
    p.ecu_side = o->ecu;
    for (int i = 0; i < 4; ++i) p.rate[i] = o->rate[i];
    p.seed = o->seed;
    p.delay_s = o->delay_ms * 1e-3;
    p.idle_s = o->idle;
    p.say = Say;
    const auto r = OnBus([&](const std::atomic<int>* stop) {
      for (const auto& text : o->inject) p.exact.push_back(can::ParseInjection(text));
      p.stop = stop;
      return can::RunProxy(p);
    });
    if (o->json) {
      nlohmann::ordered_json injected;
      const char* kinds[can::kInjectionKinds] = {"drop", "delay", "duplicate", "corrupt", "bus-off", "error-passive"};
      for (int i = 0; i < can::kInjectionKinds; ++i) injected[kinds[i]] = r.injected[i];
      const nlohmann::ordered_json j = {
          {"to_ecu", r.to_ecu}, {"to_controller", r.to_controller}, {"injected", injected}, {"ended", r.ended}};
      fmt::print("{}\n", j.dump(2));
      return 0;
    }
    fmt::print(
        "can-proxy: {} frames to the ECU, {} to the controller; injected {} drop, {} delay, {} duplicate, {} corrupt, "
        "{} bus-off, {} error-passive; ended: {}\n",
        r.to_ecu, r.to_controller, r.injected[0], r.injected[1], r.injected[2], r.injected[3], r.injected[4],
        r.injected[5], r.ended);
    return 0;
  };
}

}  // namespace crane::apps
