#include "runtime/deploy.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <csignal>
#include <cstdio>
#include <fmt/format.h>
#include <memory>
#include <vector>

#include "backends/can/can_crane.h"
#include "kinematics/kinematics.h"
#include "metrics/oscillation.h"
#include "runtime/async_log.h"
#include "backends/can/transport.h"
#include "controller/deflection_controller.h"
#include "core/atomic_file.h"
#include "controller/path/start_pose.h"
#include "core/errors.h"
#include "runtime/deploy_log.h"
#include "controller/io/control_period.h"

namespace crane::runtime {
namespace {

constexpr double kPeriod = controller::kControlPeriod;  // [s]
constexpr int64_t kPeriodUs = controller::kControlPeriodUs;

using Log = io::KeptLog;

}  // namespace

int ExitCode(const DeployResult& r) {
  const bool log_complete = r.log_error.empty() && r.log_dropped == 0 && r.log_not_written == 0;
  return r.fault.empty() && r.stopped_by.empty() && log_complete ? 0 : 1;
}

std::string SignalName(int s) {
  return s == SIGINT ? "SIGINT" : s == SIGTERM ? "SIGTERM" : s == SIGHUP ? "SIGHUP" : fmt::format("signal {}", s);
}

namespace {

// One row of the controller's CSV, as the loop hands it to the writer thread.
struct Row {
  double t = 0;
  int status = 0;
  std::array<double, 3> x{}, sent{};
  double p_a = 0, p_b = 0, u_ff = 0, u_fb = 0, u_comp = 0;
};

void WriteRow(fmt::memory_buffer& f, const Row& r) {
  fmt::format_to(
      std::back_inserter(f), "{:.2f},{},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g}\n",
      r.t, r.status, r.x[0], r.x[1], r.x[2], r.p_a, r.p_b, r.u_ff, r.u_fb, r.u_comp, r.sent[0], r.sent[1], r.sent[2]);
}

// Records kept in the rings: 60 s of the loop at 100 Hz (CSV) and of 16 frames a cycle (candump),
// so a disk that stalls for a minute loses nothing.
constexpr size_t kRowRing = 6000, kFrameRing = 96000;

constexpr const char* kDeployHeader =
    "time_s,status,x_main_m,x_knuckle_m,x_telescope_m,p_a_main_pa,p_b_main_pa,u_ff_main,u_fb_main,u_comp,u_main,"
    "u_knuckle,u_telescope\n";

// Configuration values the loop derives its bounds from, checked before anything is opened
// (exit 2 naming the key or option): the controller's configuration, the cycle count, the
// pacer's wall period, the waits.
void CheckDerived(const DeployOptions& o) {
  o.scenario.run.controller.Validate();
  const double d = o.scenario.run.duration;
  if (!(d > 0 && d <= scenario::kMaxDuration)) {
    throw InputError(fmt::format("duration: {:g} s gives {:g} cycles; at most {} s ({} cycles)", d, d / kPeriod,
                                 scenario::kMaxDuration, std::lround(scenario::kMaxDuration / kPeriod)));
  }
  if (!o.sync && !(o.time_scale >= 0.01 && o.time_scale <= 100)) {
    throw InputError(fmt::format("--time-scale: {:g} gives a cycle of {:g} s of wall time; the scale is in [0.01, 100]",
                                 o.time_scale, kPeriod / o.time_scale));
  }
  if (!(o.connect_timeout_s >= 0.1 && o.connect_timeout_s <= 3600)) {
    throw InputError(fmt::format("--connect-timeout: {:g} s is outside [0.1, 3600] s", o.connect_timeout_s));
  }
  if (!(o.sync_timeout_s >= 0.01 && o.sync_timeout_s <= 3600)) {
    throw InputError(fmt::format("--sync-timeout: {:g} s is outside [0.01, 3600] s", o.sync_timeout_s));
  }
}

// How the run ended, as the candump log's end line and crane replay say it.
std::string Outcome(const DeployResult& r, bool ran) {
  const std::string end = !r.fault.empty() ? "FAULT " + r.fault
                          : !r.stopped_by.empty()
                              ? fmt::format("stopped by {} at t = {:.2f} s", r.stopped_by, r.stop_time)
                          : !r.refused.empty() ? "refused: " + r.refused
                                               : "completed";
  return ran ? fmt::format("{}; {} cycles", end, r.cycles) : "not started; " + end;
}

}  // namespace

can::SafetyConfig CanSafety(const scenario::DeploySafety& deploy) {
  can::SafetyConfig s;
  for (int i = 0; i < 3; ++i) s.x_min[i] = deploy.position_min[i], s.x_max[i] = deploy.position_max[i];
  return s;
}

DeployResult RunDeploy(const DeployOptions& o) {
  CheckDerived(o);
  DeployResult r;
  auto say = [&](const std::string& s) {
    if (o.say) o.say(s);
  };
  r.priority_warning = core::TryRealtimePriority();
  auto warn = [&](const std::string& w) {
    if (!w.empty()) r.priority_warning += (r.priority_warning.empty() ? "" : "; ") + w;
  };
  if (o.cpu >= 0) warn(core::TryPinToCpu(o.cpu));
  if (o.lock_memory) warn(core::TryLockMemory());  // before the clock starts: locking takes a while
  auto bus = can::OpenTransport(o.can);
  Log candump(o.candump), csv(o.csv);
  csv.Write(kDeployHeader);
  const can::SafetyConfig checks = CanSafety(o.scenario.deploy);
  candump.Write(LogHeaderLine({o.sync, o.sync_timeout_s, kPeriod, checks.max_missed_cycles, o.time_scale}) +
                "\n");  // before any frame
  const std::string iface = o.can;
  AsyncLog<can::FrameRecord> frames(
      &candump, o.test_log_ring ? o.test_log_ring : kFrameRing,
      [iface](fmt::memory_buffer& f, const can::FrameRecord& r) {
        fmt::format_to(std::back_inserter(f), "{}\n", can::CandumpRecord(iface, r));
      },
      o.test_hold_log_writers);
  can::CanCraneOptions co;
  co.period = kPeriod;
  co.safety = checks;
  // Real time: the controller's frames carry the time their cycle began on the pacer's clock (controller
  // time, whole microseconds; the final frames no earlier than the last cycle's), so its replay sees a
  // stall of the loop in the log's own times (deploy_log.h).
  double began = 0.0;  // [s]
  if (frames.enabled()) co.frame_log = [&frames, &began, rt = !o.sync](const can::FrameRecord& r) {
    if (!rt || !IsControllerFrame(r.frame)) return frames.Push(r);
    can::FrameRecord stamped = r;
    stamped.time = std::max(r.time, began);
    frames.Push(stamped);
  };
  co.sync = o.sync;
  co.handshake_timeout_s = o.connect_timeout_s;
  co.sync_timeout_s = o.sync_timeout_s;
  co.stop = o.stop;
  co.progress = [&](double waited) {
    say(fmt::format("deploy: waiting for the crane ECU on {}: {:.0f} s of {:g} s", o.can, waited, o.connect_timeout_s));
  };
  can::CanCrane crane(*bus, co);
  const auto& spec = o.scenario.run;
  const auto& safety = o.scenario.deploy;

  AsyncLog<Row> rows(&csv, o.test_log_ring ? o.test_log_ring : kRowRing, WriteRow, o.test_hold_log_writers);
  // Every end of the run: the last words on the bus are neutral, stamped with the time it ended, with
  // a Stopping (or Fault) heartbeat; the logs are closed (a signal during the flush cuts it short), the
  // CSV's last row neutral, the candump log's last line the end line.
  auto finish = [&](double stop_time, bool ran) {
    r.stop_time = stop_time;
    if (crane.lifecycle() == controller::Lifecycle::kActive) crane.Deactivate(stop_time);
    crane.Shutdown(stop_time);
    for (int i = 0; i < 2; ++i) crane.Write(stop_time, kPeriod, {});
    if (!r.stopped_by.empty())
      say(fmt::format("deploy: stopped by {} at t = {:.2f} s; valves neutral", r.stopped_by, stop_time));
    r.fault = crane.fault();
    r.rejected_frames = crane.decoder().rejected();
    r.frames_heard = crane.frames_heard();
    const int signals_before = o.signals ? o.signals->load() : 0;
    auto cut = [&] { return o.signals && o.signals->load() != signals_before; };
    frames.Close(cut);
    rows.Close(cut);
    r.log_dropped = frames.dropped() + rows.dropped();
    r.log_not_written = frames.not_written() + rows.not_written();
    if (r.log_not_written > 0 && r.stopped_by.empty() && o.stop) r.stopped_by = SignalName(o.stop->load());
    candump.Write(fmt::format("{}{}\n", kLogEnd, Outcome(r, ran)));
    for (const auto* f : {&csv, &candump}) {
      const std::string e = f->WriteError();
      if (!e.empty()) r.log_error += (r.log_error.empty() ? "" : "; ") + e;
    }
  };
  // Start-up: the handshake, then where the crane really is.
  say(fmt::format("deploy: waiting up to {:g} s for the crane ECU's status and sensor frames on {}{}",
                  o.connect_timeout_s, o.can, o.sync ? " (synchronous mode)" : ""));
  controller::CraneState state;
  if (crane.Configure(0.0) != controller::IoStatus::kOk ||
      crane.Read(0.0, kPeriod, state) != controller::IoStatus::kOk) {
    if (crane.stopped()) {
      r.stopped_by = SignalName(crane.stopped());
    } else if (crane.fault().empty()) {
      crane.Fail("the crane sent no sensor data", 0.0);
    }
    if (!crane.fault().empty()) say("deploy: FAULT " + crane.fault());
    finish(0.0, false);
    return r;
  }
  const controller::Vec3 from{spec.from.x_m, spec.from.x_k, spec.from.x_t};
  r.refused = controller::StartPoseError(from, state.position, safety.start_tolerance);
  controller::Trajectory path;
  if (r.refused.empty()) {
    try {
      path = scenario::PathFromMeasured(spec, state.position);
    } catch (const InputError& e) {  // a derived duration out of range: exit 2 naming the key
      r.refused = e.what();
    }
  }
  if (!r.refused.empty()) {
    finish(0.0, false);
    return r;
  }
  say(fmt::format("deploy: crane ECU ready on {}; the path starts at the measured pose [{:.4f}, {:.4f}, {:.4f}] m",
                  o.can, state.position[0], state.position[1], state.position[2]));
  controller::DeflectionController ctrl(spec.controller, o.estimator);
  ctrl.SetPath(path);
  controller::TrackingWatchdog watchdog(safety.tracking_error_limit, safety.tracking_error_cycles);
  // The limit-cycle detector in causal form on the tip the measured cylinders give (what the verdict judges).
  metrics::OscillationWatchdog swing_z("tip z (from the cylinders)", kPeriod),
      swing_x("tip x (from the cylinders)", kPeriod);
  crane.Activate(0.0);

  const long ticks = std::lround(spec.duration / kPeriod);
  // The measured cylinders, one sample a cycle (allocated here, not in the loop), for the verdict,
  // judged after the loop (the oscillation watchdog's causal form runs in it).
  std::vector<double> times;
  std::vector<kinematics::CylinderPositions> measured;
  times.reserve(static_cast<size_t>(ticks) + 2);
  measured.reserve(static_cast<size_t>(ticks) + 2);
  core::Pacer pacer(kPeriod, o.time_scale, o.sync ? 0 : ticks + 1);  // its clock starts after the handshake
  auto row = [&](double t, controller::IoStatus status, const controller::ControllerOutput* out,
                 const controller::ValveCommand& sent) {
    Row w;
    w.t = t;
    w.status = static_cast<int>(status);
    w.x = state.position;
    w.p_a = state.p_a[0];
    w.p_b = state.p_b[0];
    if (out) w.u_ff = out->u_ff[0], w.u_fb = out->u_fb[0], w.u_comp = out->u_comp;
    w.sent = sent.u;
    rows.Push(w);
  };
  if (o.loop_hook) o.loop_hook(true);
  long k = 0;
  for (; k <= ticks; ++k) {
    if (o.stop && o.stop->load()) {
      r.stopped_by = SignalName(o.stop->load());
      break;
    }
    const double t = k * kPeriod;
    if (!o.sync) {  // a stall of the loop faults as a stall, before the read would call it missing frames
      const double late = pacer.WaitFor(k, o.stop);
      if (late < 0) {  // a signal while it slept
        r.stopped_by = SignalName(o.stop->load());
        break;
      }
      began = static_cast<double>(k * kPeriodUs + core::Pacer::LateUs(late, o.time_scale)) * 1e-6;
      const std::string stall = pacer.Stall(k, late, co.safety.max_missed_cycles);
      if (!stall.empty()) crane.Fail(stall, t);
    }
    const auto status = crane.Read(t, kPeriod, state);
    if (crane.stopped()) {  // a signal during the sync wait: this cycle is not driven
      r.stopped_by = SignalName(crane.stopped());
      break;
    }
    controller::ValveCommand cmd;
    const controller::ControllerOutput* out = nullptr;
    if (status == controller::IoStatus::kOk) {
      times.push_back(t);
      measured.push_back({state.position[0], state.position[1], state.position[2]});
      out = &ctrl.Step(state);
      cmd = out->command;
      std::string why;
      if (watchdog.Update(out->modified_reference, state.position, why)) crane.Fail(why, t);
      if (const auto tip = kinematics::TipOf(controller::NominalGeometry(), measured.back())) {
        if (swing_z.Update(t, tip->z, why) || swing_x.Update(t, tip->x, why)) crane.Fail(why, t);
      }
    }
    crane.Write(t, kPeriod, cmd);  // neutral unless the interface is active (a fault this cycle included)
    ++r.cycles;
    row(t, status, out, crane.lifecycle() == controller::Lifecycle::kActive ? cmd : controller::ValveCommand{});
    if (crane.faulted()) {
      say("deploy: FAULT " + crane.fault());
      ++k;
      break;
    }
  }
  if (o.loop_hook) o.loop_hook(false);
  const double stop_time = std::min(k, ticks) * kPeriod;
  row(stop_time, crane.faulted() ? controller::IoStatus::kFault : controller::IoStatus::kClosed, nullptr, {});
  r.timing = pacer.Statistics();
  finish(stop_time, true);
  if (!r.fault.empty()) {
    r.verdict = metrics::Failed(metrics::Verdict::kFaulted, r.fault);
  } else if (!r.stopped_by.empty()) {
    r.verdict = metrics::Failed(metrics::Verdict::kNotSettled,
                                fmt::format("stopped by {} at t = {:.2f} s", r.stopped_by, r.stop_time));
  } else {
    std::vector<double> at, tip_x, tip_z;  // a pose the kinematics cannot close is left out
    for (size_t i = 0; i < measured.size(); ++i) {
      if (const auto tip = kinematics::TipOf(controller::NominalGeometry(), measured[i])) {
        at.push_back(times[i]), tip_x.push_back(tip->x), tip_z.push_back(tip->z);
      }
    }
    // Quiet after the path the crane drove (from its measured pose: maybe longer than the scenario's).
    r.verdict =
        metrics::Judge(at, {{"tip z (from the cylinders)", &tip_z}, {"tip x (from the cylinders)", &tip_x}},
                       std::max(scenario::QuietFrom(spec), path.end()), {spec.verdict.band, spec.verdict.window});
  }
  return r;
}

}  // namespace crane::runtime
