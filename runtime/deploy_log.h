// The two comment lines crane deploy adds to its candump log, so that its
// replay runs the same checks and can say how the run ended (docs/can.md,
// "Replay"). candump's tools skip '#' lines; the frame lines stay pure candump.
//   # crane deploy: mode sync, sync_timeout_s 5, period_s 0.01, max_missed_cycles 3
//   # crane deploy: mode realtime, sync_timeout_s 5, period_s 0.01, max_missed_cycles 3, time_scale 1
//   ... frames ...
//   # crane deploy end: FAULT t = 0.54 s: no sensor frame for more than 3 cycles
// The first line is written before any frame, the last after the last one:
// a log without its end line is one whose run did not finish writing it
// (killed, crashed, or cut by a disk).
// In real time the controller's frames of cycle k are stamped with the time the cycle began on the
// pacer's clock (k periods plus how late it woke, in controller time), the crane's with k periods
// (the cycle that read them): replay judges a stall of the loop from the former.
#pragma once

#include <string>

#include "backends/can/codec.h"
#include "controller/io/control_period.h"

namespace crane::runtime {

inline constexpr const char* kLogHeader = "# crane deploy: ";
inline constexpr const char* kLogEnd = "# crane deploy end: ";

// What the header says about the run's checks.
struct LogMode {
  bool sync = false;
  double sync_timeout_s = 5.0;  // [s of wall time]
  double period_s = controller::kControlPeriod;
  int max_missed_cycles = 3;
  double time_scale = 1.0;  // real time only (a log without the field: 1)
};

std::string LogHeaderLine(const LogMode& m);
// A frame the controller sends (valve commands, heartbeat).
bool IsControllerFrame(const can::Frame& f);
// Parses a header line (starting with kLogHeader); false with `why` if it is not one.
bool ParseLogHeader(const std::string& line, LogMode& m, std::string& why);

}  // namespace crane::runtime
