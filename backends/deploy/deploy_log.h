// The two comment lines crane deploy adds to its candump log, so that its
// replay runs the same checks and can say how the run ended (docs/can.md,
// "Replay"). candump's tools skip '#' lines; the frame lines stay pure candump.
//   # crane deploy: mode sync, sync_timeout_s 5, period_s 0.01, max_missed_cycles 3
//   ... frames ...
//   # crane deploy end: FAULT t = 0.54 s: no sensor frame for more than 3 cycles
// The first line is written before any frame, the last after the last one:
// a log without its end line is one whose run did not finish writing it
// (killed, crashed, or cut by a disk).
#pragma once

#include <string>

namespace crane::deploy {

inline constexpr const char* kLogHeader = "# crane deploy: ";
inline constexpr const char* kLogEnd = "# crane deploy end: ";

// What the header says about the run's checks.
struct LogMode {
  bool sync = false;
  double sync_timeout_s = 5.0;  // [s of wall time]
  double period_s = 0.01;
  int max_missed_cycles = 3;
};

std::string LogHeaderLine(const LogMode& m);
// Parses a header line (starting with kLogHeader); false with `why` if it is not one.
bool ParseLogHeader(const std::string& line, LogMode& m, std::string& why);

}  // namespace crane::deploy
