// A fault-injecting relay between the controller and the crane ECU: every
// frame one side sends reaches the other, except those the schedule picks,
// which are dropped, delayed, duplicated or corrupted (one data bit
// flipped), or preceded by an error frame toward the controller (bus-off,
// error passive: what the controller's own CAN interface would report; error
// frames are local reports of a node's controller, not traffic the bus
// carries, so there is no such injection toward the ECU). Frames are counted from the controller's first Running
// heartbeat (which is frame 1 toward the ECU; the handshake before it is
// relayed untouched). The schedule is exact (`KIND@N`: the N-th frame toward
// one side, counted from 1) or random (a seeded rate per kind), so a run is
// reproducible. Each injection is reported with the ECU's last cycle number
// seen (EcuStatus), so that a test can tell in which control cycle the
// controller reacted. Test equipment: it never runs on the crane.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "backends/can/transport.h"

namespace crane::can {

enum class Injection { kDrop, kDelay, kDuplicate, kCorrupt, kBusOff, kErrorPassive };
inline constexpr int kInjectionKinds = 6;
const char* ToString(Injection i);
// The error frame an error injection sends (bus-off; controller problem, RX and TX error passive, with the
// error counters at 128); any other kind: none (throws std::logic_error).
Frame InjectedErrorFrame(Injection i);

struct ScheduledInjection {
  Injection kind = Injection::kDrop;
  long frame = 0;        // the N-th frame in its direction (from 1)
  bool to_ecu = false;   // direction: toward the ECU, else toward the controller
};

struct ProxyOptions {
  std::string controller_side;   // transport spec facing the controller ("udp:LOCAL:CONTROLLER_PORT")
  std::string ecu_side;          // transport spec facing the ECU
  std::vector<ScheduledInjection> exact;
  double rate[4] = {0, 0, 0, 0}; // random: probability per frame of drop, delay, duplicate, corrupt (both directions)
  uint64_t seed = 1;
  double delay_s = 0.05;         // how long a delayed frame is held [s of wall time]
  double idle_s = 30.0;          // ends after this long without a frame [s of wall time]
  const std::atomic<int>* stop = nullptr;
  std::function<void(const std::string&)> say;  // one line per injection
};

struct ProxyResult {
  long to_ecu = 0, to_controller = 0;  // frames relayed
  long injected[kInjectionKinds] = {};
  std::string ended;
};

// "drop@400", "corrupt@ecu:12", "bus-off@400", "error-passive@400", ...; throws InputError naming the text when
// malformed.
ScheduledInjection ParseInjection(const std::string& text);

// Relays until the controller's Stopping or Fault heartbeat has passed and 0.5 s more, the idle
// bound, or a signal.
ProxyResult RunProxy(const ProxyOptions& o);

}  // namespace crane::can
