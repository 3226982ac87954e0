// The real crane (or the virtual ECU) behind the controller's interface,
// over a CAN transport, with the safety rules of the deployment: a sensor
// message missing for more than `max_missed_cycles`, a sensor outside its
// plausible range, a counter or checksum fault, an error frame (bus-off,
// controller or protocol problems, ...), a malformed frame or the ECU
// reporting a fault latches a fault (the interface's error state; remote and
// standard-identifier frames and unknown identifiers are other traffic:
// counted, ignored); from
// then on every valve command is neutral and the heartbeat says Fault,
// until the operator's Reset().
//
// Lifecycle on the bus (controller/io/crane_io.h): the heartbeat says Init
// while configured or inactive, Running only while active, Fault in error,
// Stopping once shut down; it is sent after each cycle's three valve
// commands and carries the cycle number, round(time / period) mod 65536.
//
// Configure is the start-up handshake: it sends Init heartbeats and waits,
// up to `handshake_timeout_s` of wall time, for the ECU's status (Ready) and
// one complete, fresh set of sensor frames.
//
// Two timing modes:
// - real time (default): Read takes whatever arrived since the last cycle;
//   staleness is judged in cycles of controller time, and so is the ECU's
//   pace: while active, a sensor set whose EcuStatus cycle has fallen more
//   than `max_missed_cycles` behind the pace the ECU has kept since
//   Activate (the largest lead of its cycle over ours) is a fault, so an ECU
//   running slow is caught within a few cycles (at a fraction s of our speed,
//   after about 4 / (1 - s) cycles: 6 at 0.3x), not by the tracking watchdog
//   seconds later. An ECU ahead is not judged: its sets are fresh.
// - synchronous (`sync`): the ECU advances one control period per Running
//   heartbeat and answers with the next cycle's sensor set, stamped with its
//   cycle in EcuStatus; Read(t) waits (up to `sync_timeout_s` of wall time)
//   for the set of cycle round(t / period). The outcome does not depend on
//   scheduling, which is what makes the two-process tests deterministic.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <string>

#include "backends/can/codec.h"
#include "backends/can/transport.h"
#include "controller/io/crane_io.h"
#include "controller/io/control_period.h"

namespace crane::can {

struct SafetyConfig {
  int max_missed_cycles = 3;
  // The plausible position readings [m] (main, knuckle, telescope x_t): the crane's strokes with a
  // margin, given by the deploy configuration (scenario deploy.position_min/max, runtime::CanSafety);
  // no default: a CanCrane without them refuses to be made. Pressures [Pa].
  std::array<double, 3> x_min{}, x_max{};
  double p_min = -1.0e5, p_max = 400e5;
};

struct CanCraneOptions {
  double period = controller::kControlPeriod;  // [s]
  SafetyConfig safety;
  // A candump-format line for every frame sent and received, and a '#'
  // comment line naming why after each one rejected or ignored.
  // Written synchronously; a deployment passes `frame_log` instead, which
  // gets each record to format later (an AsyncLog: the loop never formats).
  std::FILE* candump = nullptr;
  std::function<void(const FrameRecord&)> frame_log;
  bool sync = false;                // synchronous mode (above)
  double handshake_timeout_s = 0;   // Configure's wait for the ECU [s of wall time]; 0: no handshake
  double sync_timeout_s = 5.0;      // sync mode: a cycle's sensor set must arrive within this [s of wall time]
  std::function<void(double waited_s)> progress;  // about once a second while Configure waits
  // A signal asking to stop (its number; 0: none): Configure's and the sync Read's waits look at it
  // at least every kStopPoll_s and give up (stopped() then says so), so no wait outlasts a signal.
  const std::atomic<int>* stop = nullptr;
  // The wall clock the waits are measured on [s] (default: steady_clock). Replay passes its log's
  // clock, which advances by each Receive timeout that finds nothing: a sync timeout recorded in a
  // log fires in its replay, at once, in the same cycle.
  std::function<double()> clock;
};

class CanCrane : public controller::CraneInterface {
 public:
  // Read drains at most this many frames per cycle (500 kbit/s carries about
  // 110 of the shortest frames in 10 ms); more latches a fault.
  static constexpr int kMaxFramesPerRead = 1000;
  static constexpr double kStopPoll_s = 0.01;  // [s of wall time]
  // Throws std::invalid_argument when a cylinder's plausible range is empty or not finite.
  CanCrane(Transport& bus, CanCraneOptions options);
  CanCrane(Transport& bus, double period, SafetyConfig safety, std::FILE* candump = nullptr);

  const Decoder& decoder() const { return decoder_; }
  // The last complete sensor set's cycle (sync mode) [-].
  uint16_t last_set_cycle() const { return set_cycle_; }
  // Every frame received, and those of ours that the decoder accepted.
  long frames_heard() const { return heard_; }
  long frames_accepted() const { return accepted_; }
  // The signal that ended a wait of Configure or Read (0: none did).
  int stopped() const { return stopped_; }

 protected:
  controller::IoStatus OnConfigure(double time) override;
  controller::IoStatus OnActivate(double time) override;
  void OnReset() override;
  controller::IoStatus DoRead(double time, double period, controller::CraneState& state) override;
  controller::IoStatus DoWrite(double time, double period, const controller::ValveCommand& command) override;

 private:
  // Real time: the last complete set's cycle against ours at `time` (header comment).
  void CheckEcuPace(double time);
  // Logs, decodes and books one received frame at controller time `time`.
  void Ingest(double time, const Frame& f);
  // The transport's receive; a transport error latches a fault (false).
  bool Receive(double time, Frame& f, double timeout_s);
  uint16_t CycleAt(double time) const;
  Controller HeartbeatState() const;
  // The frame's candump line, and `note` (why it was rejected or ignored) as a comment line after it.
  void Log(double time, const Frame& f, LogNote note = LogNote::kNone, Error e = Error::kNone);

  Transport& bus_;
  CanCraneOptions o_;
  Encoder encoder_;
  Decoder decoder_;
  Signals signals_;
  double last_positions_ = -1e300, last_pressures_ = -1e300, last_telescope_ = -1e300;
  bool have_data_ = false;
  // Sensor messages seen since the last EcuStatus, and the last complete set.
  bool got_positions_ = false, got_pressures_ = false, got_telescope_ = false;
  bool have_set_ = false, ecu_ready_ = false;
  uint16_t set_cycle_ = 0;
  // Real time, since Activate: a set completed since the last check; the ECU's cycle minus ours at the last
  // check and its largest value, unwrapped (16-bit cycles); whether there has been a check.
  bool new_set_ = false, paced_ = false;
  int16_t last_lead_ = 0;
  long lead_ = 0, best_lead_ = 0;
  long heard_ = 0, accepted_ = 0;
  int stopped_ = 0;
  // True (and stopped_ set) once options' stop flag is raised.
  bool StopAsked();
  double Now() const;
};

}  // namespace crane::can
