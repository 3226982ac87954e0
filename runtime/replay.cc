#include "runtime/replay.h"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <optional>

#include "backends/can/can_crane.h"
#include "runtime/deploy.h"
#include "runtime/deploy_log.h"
#include "core/pacer.h"
#include "controller/deflection_controller.h"
#include "controller/path/start_pose.h"
#include "core/atomic_file.h"
#include "core/errors.h"
#include "kinematics/kinematics.h"
#include "metrics/oscillation.h"
#include "controller/io/control_period.h"

namespace crane::runtime {
namespace {

constexpr int64_t kCycleUs = controller::kControlPeriodUs;

// Plays the crane's frames of a log: Receive hands out those stamped up to `now_us`. A Receive
// that finds none advances the log's clock by its timeout, so waits on that clock end at once.
class LogTransport : public can::Transport {
 public:
  LogTransport(std::deque<std::pair<int64_t, can::Frame>> frames, std::string name)
      : frames_(std::move(frames)), name_(std::move(name)) {}
  void Send(const can::Frame&) override {}  // the controller's commands go to the CSV, not back into the log
  bool Receive(can::Frame& f, double timeout_s) override {
    if (frames_.empty() || frames_.front().first > now_us) {
      clock_ += timeout_s;
      return false;
    }
    f = frames_.front().second;
    frames_.pop_front();
    return true;
  }
  const std::string& name() const override { return name_; }
  double clock() const { return clock_; }
  int64_t now_us = 0;

 private:
  std::deque<std::pair<int64_t, can::Frame>> frames_;
  std::string name_;
  double clock_ = 0.0;
};

// What a log holds, read strictly (bounds in docs/can.md, "Replay").
struct LogContent {
  std::deque<std::pair<int64_t, can::Frame>> crane;  // [us since the first line]
  std::optional<LogMode> mode;
  std::optional<std::string> end;  // the end line's text
  std::string cut, iface = "replay";
  // The controller's heartbeats [us]: the first saying Fault, the last saying Running, the last of any.
  int64_t first_fault = -1, last_running = -1, last_heartbeat = -1;
  // A real-time deploy log: how late each cycle began [us of controller time; -1: no heartbeat of it],
  // from the stamp of its first Running or Fault heartbeat (deploy_log.h).
  std::vector<int64_t> late_us;
};

// The cycle a real-time deploy log's heartbeat of 16-bit cycle `c`, stamped `at` [us], belongs to: the
// last one with that number that began at or before its stamp (a cycle begins late, never early).
int64_t CycleOf(uint16_t c, int64_t at) {
  const int64_t wraps = (at / kCycleUs - c) >= 0 ? (at / kCycleUs - c) / 65536 : -1;
  return c + 65536 * wraps;
}

constexpr std::size_t kMaxLineLength = 512;  // [characters]; candump's lines here are under 100
constexpr int64_t kMaxJump = 5000000;        // [us] between consecutive lines
constexpr int64_t kMaxDuration = 3600000000;  // [us] of log time: at most 360000 replayed cycles
constexpr std::size_t kMaxFrames = 5000000;  // crane frames kept (an hour at 100 Hz is 1.44 million)

LogContent ReadLog(const std::string& log) {
  std::error_code ec;
  if (std::filesystem::is_directory(log, ec))
    throw InputError(fmt::format("{}: is a directory, not a candump log", log));
  std::ifstream in(log, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot open the log: {}", log, std::strerror(errno)));
  LogContent c;
  can::Decoder controller;  // the recorded controller's frames: their heartbeat states
  can::Signals hb;
  std::string line, why, iface;
  // The controller's frames of a real-time deploy log are stamped when their cycle began, up to the
  // stall bound after the crane's frames of the following cycles: each side goes forward on its own.
  int64_t t0 = -1, previous = 0, previous_ctrl = 0;
  long n = 0;
  auto bad = [&](const std::string& what) { return InputError(fmt::format("{}:{}: {}", log, n, what)); };
  for (;;) {
    // One line, bounded; CRLF read exactly like LF.
    line.clear();
    bool eol = false;
    for (int ch; (ch = in.get()) != std::char_traits<char>::eof();) {
      if (ch == '\n') {
        eol = true;
        break;
      }
      if (line.size() == kMaxLineLength) {
        ++n;
        throw bad(fmt::format("line longer than {} characters", kMaxLineLength));
      }
      line.push_back(static_cast<char>(ch));
    }
    if (in.bad()) throw InputError(fmt::format("{}: read error: {}", log, std::strerror(errno)));
    if (!eol && line.empty()) break;  // the end
    ++n;
    if (!eol) {  // a crash cut it: what came before is replayed
      c.cut = fmt::format("{}:{}: the last line has no end of line (cut mid-line)", log, n);
      break;
    }
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.rfind(kLogHeader, 0) == 0) {
      LogMode m;
      if (n != 1 || !ParseLogHeader(line, m, why))
        throw bad(n != 1 ? "a crane deploy header after the first line" : why);
      c.mode = m;
      continue;
    }
    if (line.rfind(kLogEnd, 0) == 0) {
      c.end = line.substr(std::strlen(kLogEnd));
      continue;
    }
    if (line.find(" records dropped here") != std::string::npos ||
        line.find(" records not written") != std::string::npos) {
      c.cut = fmt::format("{}:{}: {}", log, n, line.substr(2));  // a gap: nothing after it is the same run's sequence
      break;
    }
    if (line.empty() || can::IsCandumpComment(line)) continue;
    if (c.end) throw bad("a frame after the deployment's end line");
    int64_t t = 0;
    can::Frame f;
    if (!can::ParseCandumpLine(line, t, iface, f, why)) throw bad(why);
    if (t0 < 0) t0 = previous = previous_ctrl = t;
    const bool stamped_at_start = c.mode && !c.mode->sync && IsControllerFrame(f);
    int64_t& before = stamped_at_start ? previous_ctrl : previous;
    if (t < before)
      throw bad(fmt::format("the timestamp goes backwards ({:.6f} after {:.6f})", t * 1e-6, before * 1e-6));
    const int64_t latest = std::max(previous, previous_ctrl);
    if (t - latest > kMaxJump) {
      throw bad(fmt::format("the timestamp jumps {:.3f} s ({:.6f} after {:.6f}; at most {} s between lines)",
                            (t - latest) * 1e-6, t * 1e-6, latest * 1e-6, kMaxJump / 1000000));
    }
    if (t - t0 > kMaxDuration)
      throw bad(fmt::format("the log is longer than {} s, replay's bound", kMaxDuration / 1000000));
    before = t;
    c.iface = iface;
    if (IsControllerFrame(f)) {
      if (f.id == can::kHeartbeat && controller.Decode(f, hb) == can::Error::kNone) {
        int64_t at = t - t0;
        if (stamped_at_start) {  // the cycle's own time; how late it began, once per cycle of the loop
          const int64_t k = CycleOf(hb.controller_cycle, at);
          const bool loop = hb.controller == can::Controller::kRunning || hb.controller == can::Controller::kFault;
          if (k >= 0 && loop) {
            if (static_cast<size_t>(k) >= c.late_us.size()) c.late_us.resize(static_cast<size_t>(k) + 1, -1);
            if (c.late_us[static_cast<size_t>(k)] < 0) c.late_us[static_cast<size_t>(k)] = at - k * kCycleUs;
          }
          at = std::max<int64_t>(0, k) * kCycleUs;
        }
        c.last_heartbeat = at;
        if (hb.controller == can::Controller::kRunning) c.last_running = at;
        if (hb.controller == can::Controller::kFault && c.first_fault < 0) c.first_fault = at;
      }
      continue;  // the recorded controller's own frames: the replay makes its own
    }
    if (c.crane.size() == kMaxFrames) throw bad(fmt::format("more than {} crane frames, replay's bound", kMaxFrames));
    c.crane.push_back({t - t0, f});
  }
  if (c.mode && !c.end && c.cut.empty())
    c.cut = fmt::format("{}:{}: no end line: the deployment did not finish its log (killed or crashed)", log, n);
  return c;
}

// The fault of an end line ("FAULT t = 0.54 s: cause; 55 cycles"), or "".
std::string LoggedFault(const std::string& end) {
  const auto at = end.find("FAULT ");
  if (at == std::string::npos) return "";
  std::string f = end.substr(at + 6);
  const auto cycles = f.rfind("; ");
  if (cycles != std::string::npos && f.size() >= 7 && f.compare(f.size() - 7, 7, " cycles") == 0) f.resize(cycles);
  return f;
}

}  // namespace

ReplayResult Replay(const std::string& log, const scenario::Scenario& scenario,
                    const controller::DeflectionEstimator* estimator, const std::string& csv_path) {
  if (csv_path.empty()) throw InputError("replay: no output CSV path");
  scenario.run.controller.Validate();  // before the log is read
  std::error_code ec;
  for (const std::string& written : {csv_path, csv_path + ".tmp"}) {  // the CSV and its temporary
    if (std::filesystem::equivalent(written, log, ec)) {
      throw InputError(fmt::format("replay: --csv {} would overwrite the log {} it replays", csv_path, log));
    }
  }
  LogContent c = ReadLog(log);
  ReplayResult r;
  r.cut = c.cut;
  r.logged_end = c.end.value_or("");
  // Where the deployment's loop ended: the cycle whose heartbeat first said Fault, else its last
  // Running cycle; a log without the controller's heartbeats (another recorder's) to its last frame.
  int64_t end_us = c.first_fault >= 0 ? c.first_fault : c.last_running;
  if (c.last_heartbeat < 0) {
    if (c.crane.empty()) throw InputError(fmt::format("{}: no crane frames in the log", log));
    end_us = c.crane.back().first;
  }
  r.frames = static_cast<long>(c.crane.size());
  can::CanCraneOptions co;
  co.safety = CanSafety(scenario.deploy);  // the deployment's ranges, as deploy checks them
  co.sync = c.mode && c.mode->sync;
  if (c.mode) co.sync_timeout_s = c.mode->sync_timeout_s, co.safety.max_missed_cycles = c.mode->max_missed_cycles;
  // A real-time deploy log: the pacer's stall check on the stamps of each cycle's start, as deploy runs it.
  const bool judge_stall = c.mode && !c.mode->sync;
  const double wall_period = c.mode ? c.mode->period_s / c.mode->time_scale : 0.0;
  long overruns = 0;
  LogTransport bus(std::move(c.crane), c.iface);
  co.clock = [&bus] { return bus.clock(); };
  can::CanCrane crane(bus, co);
  const auto& spec = scenario.run;
  controller::DeflectionController ctrl(spec.controller, estimator);
  controller::TrackingWatchdog watchdog(scenario.deploy.tracking_error_limit, scenario.deploy.tracking_error_cycles);
  metrics::OscillationWatchdog swing_z("tip z (from the cylinders)", controller::kControlPeriod),
      swing_x("tip x (from the cylinders)", controller::kControlPeriod);
  io::AtomicFile file(csv_path);
  file.OpenOrThrow();
  file.Write("time_s,status,x_main_m,x_knuckle_m,x_telescope_m,u_comp,u_main,u_knuckle,u_telescope\n");
  controller::CraneState state;
  bool path_set = false;
  crane.Configure(0.0);  // no handshake: the log is what the crane said
  crane.Activate(0.0);
  for (long k = 0; end_us >= 0 && k * kCycleUs <= end_us; ++k) {
    const double t = k * controller::kControlPeriod;
    bus.now_us = k * kCycleUs;
    if (judge_stall && static_cast<size_t>(k) < c.late_us.size() && c.late_us[static_cast<size_t>(k)] >= 0) {
      const double late = core::Pacer::LateFromUs(c.late_us[static_cast<size_t>(k)], c.mode->time_scale);
      if (core::Pacer::Overrun(late, wall_period)) ++overruns;
      const std::string stall = core::Pacer::Stall(k, late, c.mode->max_missed_cycles, wall_period, overruns);
      if (!stall.empty()) crane.Fail(stall, t);
    }
    const auto status = crane.Read(t, controller::kControlPeriod, state);
    controller::ValveCommand cmd;
    double u_comp = 0;
    if (status == controller::IoStatus::kOk) {
      if (!path_set) {  // as deploy: the start pose checked (a deploy log's), the path from the first measured pose
        const controller::Vec3 from{spec.from.x_m, spec.from.x_k, spec.from.x_t};
        if (c.mode) r.refused = controller::StartPoseError(from, state.position, scenario.deploy.start_tolerance);
        if (!r.refused.empty()) break;
        ctrl.SetPath(scenario::PathFromMeasured(spec, state.position));
        path_set = true;
      }
      const auto& o = ctrl.Step(state);
      cmd = o.command;
      u_comp = o.u_comp;
      std::string why;
      if (watchdog.Update(o.modified_reference, state.position, why)) crane.Fail(why, t);
      if (const auto tip = kinematics::TipOf(controller::NominalGeometry(),
                                             {state.position[0], state.position[1], state.position[2]})) {
        if (swing_z.Update(t, tip->z, why) || swing_x.Update(t, tip->x, why)) crane.Fail(why, t);
      }
      if (crane.faulted()) cmd = {}, u_comp = 0;  // the cycle's write is neutral, as deploy's
    }
    file.Print("{:.2f},{},{:.9g},{:.9g},{:.9g},{:.6g},{:.6g},{:.6g},{:.6g}\n", t, static_cast<int>(status),
               state.position[0], state.position[1], state.position[2], u_comp, cmd.u[0], cmd.u[1], cmd.u[2]);
    ++r.cycles;
    r.end_time = t;
    if (crane.faulted()) break;  // deploy's loop ends in the cycle of its fault
  }
  file.CommitOrThrow();
  r.fault = crane.fault();
  const std::string logged = LoggedFault(r.logged_end);
  if (r.fault.empty() && r.refused.empty() && !logged.empty()) {
    r.fault = logged;  // a fault no frame of the log shows (a failing socket; a stall in a log older than the cycle
                       // stamps): the deployment's word
    r.fault_from_log = true;
  }
  if (const auto at = r.logged_end.find("stopped by "); at != std::string::npos) {
    r.stopped_by = r.logged_end.substr(at + 11, r.logged_end.find(';', at) - at - 11);
  }
  const bool logged_refused = r.logged_end.find("refused: ") != std::string::npos;
  r.same_end = c.end && (logged.empty() ? r.fault.empty() : logged == r.fault) && logged_refused == !r.refused.empty();
  return r;
}

}  // namespace crane::runtime
