#include "backends/deploy/deploy.h"

#include <cstdio>
#include <fmt/format.h>
#include <memory>
#include <vector>

#include "backends/can/can_crane.h"
#include "backends/can/transport.h"
#include "controller/io/atomic_file.h"
#include "controller/deflection_controller.h"
#include "sim/analysis.h"
#include "sim/experiment.h"
#include "sim/model.h"
#include "sim/sim_crane.h"

namespace crane::deploy {
namespace {

// A log kept whatever ends the run (a fault, a signal, an exception).
struct Log : io::AtomicFile {
  explicit Log(const std::string& path) : io::AtomicFile(path, /*keep_partial=*/true) {
    if (!OpenError().empty()) throw sim::ModelError(OpenError());
  }
  std::FILE* f = get();
};

}  // namespace

DeployResult RunDeploy(const DeployOptions& o) {
  DeployResult r;
  r.priority_warning = TryRealtimePriority();
  auto bus = can::OpenTransport(o.can);
  Log candump(o.candump), csv(o.csv);
  can::CanCrane crane(*bus, 0.01, {}, candump.f);
  const auto& spec = o.scenario.run;
  controller::DeflectionController ctrl(spec.controller, kinematics::DefaultGeometry(), o.estimator);
  const double duration = spec.path_duration > 0 ? spec.path_duration : sim::PathDuration(spec.from, spec.to);
  ctrl.SetPath(controller::Trajectory({spec.from.x_m, spec.from.x_k, spec.from.x_t}, {spec.to.x_m, spec.to.x_k, spec.to.x_t},
                                      spec.path_start, duration));
  if (csv.f) std::fputs("time_s,status,x_main_m,x_knuckle_m,x_telescope_m,p_a_main_pa,p_b_main_pa,u_ff_main,u_fb_main,u_comp,u_main,u_knuckle,u_telescope\n", csv.f);
  Pacer pacer(0.01, o.time_scale);
  const long ticks = std::lround(spec.duration / 0.01);
  controller::CraneState state;
  for (long k = 0; k <= ticks; ++k) {
    if (o.stop && o.stop->load()) break;
    pacer.WaitFor(k);
    const double t = k * 0.01;
    const auto status = crane.Read(t, 0.01, state);
    controller::ValveCommand cmd;
    const controller::ControllerOutput* out = nullptr;
    if (status == controller::IoStatus::kOk) {
      out = &ctrl.Step(state);
      cmd = out->command;
    }
    crane.Write(t, 0.01, cmd);  // neutral unless the crane is healthy and sending
    ++r.cycles;
    if (csv.f) {
      fmt::print(csv.f, "{:.2f},{},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g}\n", t,
                 static_cast<int>(status), state.position[0], state.position[1], state.position[2], state.p_a[0],
                 state.p_b[0], out ? out->u_ff[0] : 0.0, out ? out->u_fb[0] : 0.0, out ? out->u_comp : 0.0, cmd.u[0],
                 cmd.u[1], cmd.u[2]);
    }
  }
  // Whatever ended the loop, the last word on the bus is neutral.
  controller::ValveCommand neutral;
  for (int i = 0; i < 3; ++i) crane.Write(ticks * 0.01, 0.01, neutral);
  r.fault = crane.fault();
  r.timing = pacer.Statistics();
  r.rejected_frames = crane.decoder().rejected();
  return r;
}

EcuSimResult RunEcuSim(const EcuSimOptions& o) {
  EcuSimResult r;
  const auto& spec = o.scenario.run;
  auto bus = can::OpenTransport(o.can);
  auto model = sim::LoadModel(o.scenario.model_path.empty() ? sim::DefaultModelPath() : o.scenario.model_path,
                              spec.plugin_overrides);
  auto data = sim::MakeData(model.get());
  mjModel* m = model.get();
  mjData* d = data.get();
  const sim::Crane crane(m);
  crane.SetPayload(m, d, spec.payload_kg);
  sim::SolveStatic(m, d, crane, spec.from);
  sim::HoldWithActuators(m, d, crane);
  d->time = 0.0;
  sim::SimulatedCrane io(m, d, crane);
  if (spec.impulse) io.SetLoadImpulse(spec.impulse->time, spec.impulse->time + spec.impulse->duration, spec.impulse->force);
  Log csv(o.csv);
  if (csv.f) std::fputs("time_s,tip_x_m,tip_z_m,x_main_m,x_knuckle_m,x_telescope_m,u_main,u_knuckle,u_telescope,heartbeat_ok\n", csv.f);
  can::Encoder enc;
  can::Decoder dec;
  can::Signals in;
  Pacer pacer(0.01, o.time_scale);
  const long ticks = std::lround((spec.duration + o.extra_s) / 0.01);
  double last_heartbeat = -1e300, last_heard = -1e300;
  bool neutral = true;
  std::vector<double> times, tips;
  controller::CraneState state;
  for (long k = 0; k <= ticks; ++k) {
    if (o.stop && o.stop->load()) break;
    pacer.WaitFor(k);
    const double t = k * 0.01;
    if (io.Read(t, 0.01, state) != controller::IoStatus::kOk) {
      r.fault = io.fault();
      bus->Send(enc.EcuStatus(can::Ecu::kFault, 1));
      break;
    }
    bus->Send(enc.Positions(state.position[0], state.position[1], state.position[2]));
    bus->Send(enc.PressuresMainKnuckle(state.p_a[0], state.p_b[0], state.p_a[1], state.p_b[1]));
    bus->Send(enc.PressuresTelescope(state.p_a[2], state.p_b[2]));
    bus->Send(enc.EcuStatus(can::Ecu::kReady, 0));
    can::Frame f;
    while (bus->Receive(f, 0.0)) {
      if (dec.Decode(f, in) == can::Error::kNone && f.id == can::kHeartbeat) {
        last_heard = t;
        last_heartbeat = in.controller == can::Controller::kRunning ? t : -1e300;
      }
    }
    // The controller has come and gone: the deployment is over.
    if (last_heard > -1e299 && t - last_heard > o.linger_s) break;
    // The valves act only while the controller's heartbeat says Running.
    const bool alive = t - last_heartbeat <= 3.5 * 0.01;
    if (!alive && !neutral) ++r.heartbeat_losses;
    neutral = !alive;
    controller::ValveCommand cmd;
    if (alive) cmd.u = {in.valve[0], in.valve[1], in.valve[2]};
    io.Write(t, 0.01, cmd);
    const auto tip = io.TrackerTip();
    times.push_back(t);
    tips.push_back(tip.z);
    if (csv.f) {
      fmt::print(csv.f, "{:.2f},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.6g},{:.6g},{:.6g},{}\n", t, tip.x, tip.z,
                 state.position[0], state.position[1], state.position[2], cmd.u[0], cmd.u[1], cmd.u[2], alive ? 1 : 0);
    }
    ++r.cycles;
  }
  r.final_tip_z = sim::FinalValue(times, tips, 5.0);
  r.rejected_frames = dec.rejected();
  return r;
}

}  // namespace crane::deploy
