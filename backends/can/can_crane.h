// The real crane (or the virtual ECU) behind the controller's interface,
// over a CAN transport, with the safety rules of the deployment: a sensor
// message missing for more than `max_missed_cycles`, a sensor outside its
// plausible range, a counter or checksum fault, an error frame (bus-off,
// controller or protocol problems, ...), a malformed frame or the ECU
// reporting a fault latches a fault (remote and standard-identifier frames
// and unknown identifiers are other traffic: counted, ignored); from then on every valve command is
// neutral and the heartbeat says Fault, until Reset().
#pragma once

#include <cstdio>
#include <string>

#include "backends/can/codec.h"
#include "backends/can/transport.h"
#include "controller/io/crane_io.h"

namespace crane::can {

struct SafetyConfig {
  int max_missed_cycles = 3;
  // Plausible sensor ranges: the strokes with a margin, and pressures [Pa].
  double x_min[3] = {0.04, 0.07, 0.98}, x_max[3] = {0.78, 0.82, 8.96};
  double p_min = -1.0e5, p_max = 400e5;
};

class CanCrane : public controller::CraneInterface {
 public:
  // Read drains at most this many frames per cycle (500 kbit/s carries about
  // 110 of the shortest frames in 10 ms); more latches a fault.
  static constexpr int kMaxFramesPerRead = 1000;
  // `candump`, if given, gets a candump-format line for every frame sent and
  // received, and a '#' comment line naming why after each one rejected or ignored.
  CanCrane(Transport& bus, double period = 0.01, SafetyConfig safety = {}, std::FILE* candump = nullptr);

  controller::IoStatus Read(double time, double period, controller::CraneState& state) override;
  controller::IoStatus Write(double time, double period, const controller::ValveCommand& command) override;

  bool faulted() const { return !fault_.empty(); }
  const std::string& fault() const { return fault_; }
  void Reset();
  const Decoder& decoder() const { return decoder_; }

 private:
  void Latch(const std::string& why, double time);
  // The frame's candump line, and `note` (why it was rejected or ignored) as a comment line after it.
  void Log(double time, const Frame& f, const std::string& note = "");

  Transport& bus_;
  double period_;
  SafetyConfig safety_;
  std::FILE* candump_;
  Encoder encoder_;
  Decoder decoder_;
  Signals signals_;
  double last_positions_ = -1e300, last_pressures_ = -1e300, last_telescope_ = -1e300;
  bool have_data_ = false;
  std::string fault_;
};

}  // namespace crane::can
