#include "backends/deploy/deploy.h"

#include <array>
#include <csignal>
#include <cstdio>
#include <fmt/format.h>
#include <memory>
#include <vector>

#include "backends/can/can_crane.h"
#include "kinematics/kinematics.h"
#include "backends/deploy/async_log.h"
#include "backends/can/transport.h"
#include "controller/deflection_controller.h"
#include "core/atomic_file.h"
#include "controller/path/start_pose.h"
#include "core/errors.h"

namespace crane::deploy {
namespace {

constexpr double kPeriod = 0.01;  // [s]

using Log = io::KeptLog;

std::string SignalName(int s) { return s == SIGINT ? "SIGINT" : s == SIGTERM ? "SIGTERM" : fmt::format("signal {}", s); }

// One row of the controller's CSV, as the loop hands it to the writer thread.
struct Row {
  double t = 0;
  int status = 0;
  std::array<double, 3> x{}, sent{};
  double p_a = 0, p_b = 0, u_ff = 0, u_fb = 0, u_comp = 0;
};

void WriteRow(io::AtomicFile& f, const Row& r) {
  f.Print("{:.2f},{},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g}\n", r.t, r.status,
             r.x[0], r.x[1], r.x[2], r.p_a, r.p_b, r.u_ff, r.u_fb, r.u_comp, r.sent[0], r.sent[1], r.sent[2]);
}

// Records kept in the rings: 60 s of the loop at 100 Hz (CSV) and of 16 frames a cycle (candump),
// so a disk that stalls for a minute loses nothing.
constexpr size_t kRowRing = 6000, kFrameRing = 96000;

constexpr const char* kDeployHeader =
    "time_s,status,x_main_m,x_knuckle_m,x_telescope_m,p_a_main_pa,p_b_main_pa,u_ff_main,u_fb_main,u_comp,u_main,"
    "u_knuckle,u_telescope\n";

}  // namespace

DeployResult RunDeploy(const DeployOptions& o) {
  DeployResult r;
  auto say = [&](const std::string& s) {
    if (o.say) o.say(s);
  };
  r.priority_warning = TryRealtimePriority();
  auto warn = [&](const std::string& w) {
    if (!w.empty()) r.priority_warning += (r.priority_warning.empty() ? "" : "; ") + w;
  };
  if (o.cpu >= 0) warn(TryPinToCpu(o.cpu));
  if (o.lock_memory) warn(TryLockMemory());  // before the clock starts: locking takes a while
  auto bus = can::OpenTransport(o.can);
  Log candump(o.candump), csv(o.csv);
  csv.Write(kDeployHeader);
  const std::string iface = o.can;
  AsyncLog<can::FrameRecord> frames(&candump, kFrameRing, [iface](io::AtomicFile& f, const can::FrameRecord& r) {
    f.Print("{}\n", can::CandumpRecord(iface, r));
  });
  AsyncLog<Row> rows(&csv, kRowRing, WriteRow);
  can::CanCraneOptions co;
  co.period = kPeriod;
  if (frames.enabled()) co.frame_log = [&frames](const can::FrameRecord& r) { frames.Push(r); };
  co.sync = o.sync;
  co.handshake_timeout_s = o.connect_timeout_s;
  co.sync_timeout_s = o.sync_timeout_s;
  co.progress = [&](double waited) {
    say(fmt::format("deploy: waiting for the crane ECU on {}: {:.0f} s of {:.0f} s", o.can, waited, o.connect_timeout_s));
  };
  can::CanCrane crane(*bus, co);
  const auto& spec = o.scenario.run;
  const auto& safety = o.scenario.deploy;

  // Start-up: the handshake, then where the crane really is.
  say(fmt::format("deploy: waiting up to {:.0f} s for the crane ECU's status and sensor frames on {}{}",
                  o.connect_timeout_s, o.can, o.sync ? " (synchronous mode)" : ""));
  controller::CraneState state;
  if (crane.Configure(0.0) != controller::IoStatus::kOk || crane.Read(0.0, kPeriod, state) != controller::IoStatus::kOk) {
    r.fault = crane.fault().empty() ? "the crane sent no sensor data" : crane.fault();
    say("deploy: FAULT " + r.fault);
    crane.Shutdown(0.0);
    r.rejected_frames = crane.decoder().rejected();
    return r;
  }
  const controller::Vec3 from{spec.from.x_m, spec.from.x_k, spec.from.x_t};
  r.refused = controller::StartPoseError(from, state.position, safety.start_tolerance);
  if (!r.refused.empty()) {
    crane.Shutdown(0.0);
    return r;
  }
  say(fmt::format("deploy: crane ECU ready on {}; the path starts at the measured pose [{:.4f}, {:.4f}, {:.4f}] m",
                  o.can, state.position[0], state.position[1], state.position[2]));
  controller::DeflectionController ctrl(spec.controller, o.estimator);
  ctrl.SetPath(scenario::PathFromMeasured(spec, state.position));
  controller::TrackingWatchdog watchdog(safety.tracking_error_limit, safety.tracking_error_cycles);
  crane.Activate(0.0);

  const long ticks = std::lround(spec.duration / kPeriod);
  // The measured cylinders, one sample a cycle (allocated here, not in the loop), for the verdict:
  // their tip is computed after the loop, not in the 100 Hz step.
  std::vector<double> times;
  std::vector<kinematics::CylinderPositions> measured;
  times.reserve(static_cast<size_t>(ticks) + 2);
  measured.reserve(static_cast<size_t>(ticks) + 2);
  Pacer pacer(kPeriod, o.time_scale, o.sync ? 0 : ticks + 1);  // its clock starts after the handshake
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
      const std::string stall = pacer.Stall(k, pacer.WaitFor(k), co.safety.max_missed_cycles);
      if (!stall.empty()) crane.Fail(stall, t);
    }
    const auto status = crane.Read(t, kPeriod, state);
    controller::ValveCommand cmd;
    const controller::ControllerOutput* out = nullptr;
    if (status == controller::IoStatus::kOk) {
      times.push_back(t);
      measured.push_back({state.position[0], state.position[1], state.position[2]});
      out = &ctrl.Step(state);
      cmd = out->command;
      std::string why;
      if (watchdog.Update(out->modified_reference, state.position, why)) crane.Fail(why, t);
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
  // Whatever ended the loop, the last words on the bus are neutral, stamped
  // with the time it ended, with a Stopping (or Fault) heartbeat.
  r.stop_time = std::min(k, ticks) * kPeriod;
  if (crane.lifecycle() == controller::Lifecycle::kActive) crane.Deactivate(r.stop_time);
  crane.Shutdown(r.stop_time);
  for (int i = 0; i < 2; ++i) crane.Write(r.stop_time, kPeriod, {});
  row(r.stop_time, crane.faulted() ? controller::IoStatus::kFault : controller::IoStatus::kClosed, nullptr, {});
  if (!r.stopped_by.empty()) say(fmt::format("deploy: stopped by {} at t = {:.2f} s; valves neutral", r.stopped_by, r.stop_time));
  r.fault = crane.fault();
  if (!r.fault.empty()) {
    r.verdict = metrics::Failed(metrics::Verdict::kFaulted, r.fault);
  } else if (!r.stopped_by.empty()) {
    r.verdict = metrics::Failed(metrics::Verdict::kNotSettled, fmt::format("stopped by {} at t = {:.2f} s", r.stopped_by, r.stop_time));
  } else {
    std::vector<double> at, tip_x, tip_z;  // a pose the kinematics cannot close is left out
    for (size_t i = 0; i < measured.size(); ++i) {
      if (const auto tip = kinematics::TipOf(kinematics::NominalGeometry(), measured[i])) {
        at.push_back(times[i]), tip_x.push_back(tip->x), tip_z.push_back(tip->z);
      }
    }
    r.verdict = metrics::Judge(at, {{"tip z (from the cylinders)", &tip_z}, {"tip x (from the cylinders)", &tip_x}},
                               scenario::QuietFrom(spec), spec.verdict);
  }
  r.timing = pacer.Statistics();
  r.rejected_frames = crane.decoder().rejected();
  r.log_dropped = frames.dropped() + rows.dropped();
  // A log that failed does not stop the crane; it is reported once the loop has ended.
  frames.Close();
  rows.Close();
  for (const auto* f : {&csv, &candump}) {
    const std::string e = f->WriteError();
    if (!e.empty()) r.log_error += (r.log_error.empty() ? "" : "; ") + e;
  }
  return r;
}

}  // namespace crane::deploy
