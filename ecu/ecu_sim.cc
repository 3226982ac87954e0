#include "ecu/ecu_sim.h"

#include <cmath>
#include <cstdio>
#include <fmt/format.h>
#include <vector>

#include "backends/can/codec.h"
#include "backends/can/transport.h"
#include "core/pacer.h"
#include "core/atomic_file.h"
#include "sim/plant.h"
#include "sim/sim_crane.h"
#include "metrics/deflection.h"  // FinalValue: the metric lockstep reports
#include "sim/model.h"
#include "sim/sim_crane.h"
#include "controller/io/control_period.h"

namespace crane::ecu {
namespace {

constexpr double kPeriod = controller::kControlPeriod;  // [s]

using Log = io::KeptLog;

}  // namespace

EcuSimResult RunEcuSim(const EcuSimOptions& o) {
  EcuSimResult r;
  const auto& spec = o.scenario.run;
  spec.controller.Validate();  // the configuration deploy runs on this scenario: refused by both ends alike
  auto bus = can::OpenTransport(o.can);
  auto model = sim::LoadModel(o.scenario.model_path.empty() ? sim::DefaultModelPath() : o.scenario.model_path,
                              spec.plugin_overrides);
  auto data = sim::MakeData(model.get());
  mjModel* m = model.get();
  mjData* d = data.get();
  const sim::CraneModel crane(m);
  sim::PreparePlant(m, d, crane, spec);  // the very plant the lockstep run builds
  sim::SimulatedCrane io(m, d, crane, spec);  // impulses and sensors as lockstep's
  io.Configure(0.0);
  io.Activate(0.0);
  Log csv(o.csv);
  csv.Write("time_s,tip_x_m,tip_z_m,x_main_m,x_knuckle_m,x_telescope_m,u_main,u_knuckle,u_telescope,heartbeat_ok\n");
  can::Encoder enc;
  can::Decoder dec;
  can::Signals in;
  const long ticks = std::lround((spec.duration + o.extra_s) / kPeriod);
  std::vector<double> times, tips, tips_x;
  controller::CraneState state;
  uint8_t fault_code = 0;
  bool got_valve[3] = {false, false, false};
  auto send_set = [&](long c) {
    const auto cycle = static_cast<uint16_t>(c & 0xFFFF);
    bus->Send(enc.Positions(state.position[0], state.position[1], state.position[2]));
    bus->Send(enc.PressuresMainKnuckle(state.p_a[0], state.p_b[0], state.p_a[1], state.p_b[1]));
    bus->Send(enc.PressuresTelescope(state.p_a[2], state.p_b[2]));
    bus->Send(fault_code ? enc.EcuStatus(can::Ecu::kFault, fault_code, cycle)
                         : enc.EcuStatus(can::Ecu::kReady, 0, cycle));
  };
  // A controller frame that fails its checks (checksum, counter, length, range) is an ECU fault:
  // code 2, reported in every EcuStatus from then on, valves neutral.
  auto decode = [&](const can::Frame& f) {
    const can::Error e = dec.Decode(f, in);
    const bool ours = f.id == can::kHeartbeat || f.id == can::kValveCommand[0] || f.id == can::kValveCommand[1] ||
                      f.id == can::kValveCommand[2];
    if (e != can::Error::kNone && ours && !fault_code) {
      fault_code = 2;
      r.fault = fmt::format("a command frame {:08X} was rejected: {}", f.id, can::ToString(e));
    }
    for (int v = 0; v < 3; ++v)
      if (e == can::Error::kNone && f.id == can::kValveCommand[v]) got_valve[v] = true;
    // A Running heartbeat closes the cycle's command set: all three valves must have come with it.
    if (e == can::Error::kNone && f.id == can::kHeartbeat) {
      if (in.controller == can::Controller::kRunning && !(got_valve[0] && got_valve[1] && got_valve[2]) &&
          !fault_code) {
        fault_code = 2;
        r.fault = "a Running heartbeat without its three valve commands";
      }
      got_valve[0] = got_valve[1] = got_valve[2] = false;
    }
    return e == can::Error::kNone;
  };
  // One cycle's record: the tip the laser tracker sees at t and the valves applied from t.
  auto record = [&](double t, const controller::ValveCommand& cmd, bool alive) {
    const auto tip = io.TrackerTip();
    times.push_back(t);
    tips.push_back(tip.z);
    tips_x.push_back(tip.x);
    csv.Print("{:.2f},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.6g},{:.6g},{:.6g},{}\n", t, tip.x, tip.z, state.position[0],
              state.position[1], state.position[2], cmd.u[0], cmd.u[1], cmd.u[2], alive ? 1 : 0);
    ++r.cycles;
  };
  auto plant_fault = [&]() {
    r.fault = io.fault();
    bus->Send(enc.EcuStatus(can::Ecu::kFault, 1));
  };

  if (o.sync) {
    // The controller's Running heartbeat of cycle c steps the plant from t_c to t_c+1; an Init heartbeat asks for
    // cycle c's set again (the start-up handshake); anything of another cycle is a duplicate and ignored.
    long c = 0;
    if (io.Read(0.0, kPeriod, state) != controller::IoStatus::kOk) {
      plant_fault();
      return r;
    }
    bool heard = false;
    long since_step = 0, answered = -1;
    while (r.ended.empty()) {
      if (o.stop && o.stop->load()) {
        r.ended = "stopped by a signal";
        break;
      }
      can::Frame f;
      if (++since_step > 100000) {  // a flood without the controller's heartbeat: not a deployment
        r.ended = fmt::format("100000 frames at cycle {} without a Running heartbeat", c);
        break;
      }
      if (!bus->Receive(f, o.wait_s)) {
        r.ended = heard ? fmt::format("the controller fell silent at cycle {} ({:.0f} s)", c, o.wait_s)
                        : fmt::format("no controller within {:.0f} s", o.wait_s);
        break;
      }
      if (!decode(f) || f.id != can::kHeartbeat) continue;
      heard = true;
      const bool now = in.controller_cycle == static_cast<uint16_t>(c & 0xFFFF);
      switch (in.controller) {
        case can::Controller::kInit:
          // Answered once per cycle: how many hellos the controller sent before the ECU was up
          // must not change what follows.
          if (now && answered != c) send_set(c), answered = c;
          break;
        case can::Controller::kRunning:
          if (!now) break;
          {
            const double t = c * kPeriod;
            controller::ValveCommand cmd;
            if (!fault_code) cmd.u = {in.valve[0], in.valve[1], in.valve[2]};
            io.Write(t, kPeriod, cmd);
            record(t, cmd, !fault_code);
            ++c;
            since_step = 0;
            if (io.Read(c * kPeriod, kPeriod, state) != controller::IoStatus::kOk) {
              plant_fault();
              r.ended = "the plant faulted";
              break;
            }
            if (c > ticks) {
              r.ended = "the scenario's duration and the allowance are over";
              break;
            }
            send_set(c);
          }
          break;
        case can::Controller::kStopping: r.ended = "the controller stopped"; break;
        case can::Controller::kFault: r.ended = "the controller faulted"; break;
      }
    }
  } else {
    core::Pacer pacer(kPeriod, o.time_scale, ticks + 1);
    double last_heartbeat = -1e300, last_heard = -1e300;
    bool neutral = true;
    for (long k = 0; k <= ticks && r.ended.empty(); ++k) {
      if (o.stop && o.stop->load()) {
        r.ended = "stopped by a signal";
        break;
      }
      pacer.WaitFor(k);
      const double t = k * kPeriod;
      if (io.Read(t, kPeriod, state) != controller::IoStatus::kOk) {
        plant_fault();
        break;
      }
      send_set(k);
      can::Frame f;
      for (int n = 0; n < 256 && bus->Receive(f, 0.0); ++n) {
        if (decode(f) && f.id == can::kHeartbeat) {
          last_heard = t;
          last_heartbeat = in.controller == can::Controller::kRunning ? t : -1e300;
          if (in.controller == can::Controller::kStopping) r.ended = "the controller stopped";
        }
      }
      // The controller has come and gone: the deployment is over.
      if (last_heard > -1e299 && t - last_heard > o.linger_s) r.ended = "the controller's heartbeat stopped";
      // The valves act only while the controller's heartbeat says Running.
      const bool alive = t - last_heartbeat <= 3.5 * kPeriod && !fault_code;
      if (!alive && !neutral) ++r.heartbeat_losses;
      neutral = !alive;
      controller::ValveCommand cmd;
      if (alive) cmd.u = {in.valve[0], in.valve[1], in.valve[2]};
      io.Write(t, kPeriod, cmd);
      record(t, cmd, alive);
    }
    if (r.ended.empty() && r.fault.empty()) r.ended = "the scenario's duration and the allowance are over";
  }
  r.final_tip_z = metrics::FinalValue(times, tips, spec.verdict.window);
  r.verdict = !r.fault.empty() ? metrics::Failed(metrics::Verdict::kFaulted, r.fault)
                               : metrics::Judge(times, {{"tip z", &tips}, {"tip x", &tips_x}},
                                                scenario::QuietFrom(spec), {spec.verdict.band, spec.verdict.window});
  r.rejected_frames = dec.rejected();
  r.log_error = csv.WriteError();
  return r;
}

}  // namespace crane::ecu
