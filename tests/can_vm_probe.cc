// The SocketCAN transport on a real kernel CAN stack: run inside the virtual
// machine of tests/vcan_vm_test.sh (this machine's kernel has no AF_CAN), on
// vcan0, as the guest's /init tells it. One check per subcommand; each prints
// "probe: CHECK ok: ..." with its figures, or "probe: CHECK FAIL: ..." and
// exits 1. The queue conditions (a plugged qdisc, the txqueuelen) are set by
// the init script before each run; `down` takes the interface down itself.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fmt/format.h>
#include <functional>
#include <string>

#include "backends/can/can_crane.h"
#include "tests/can_safety.h"
#include "backends/can/fault_proxy.h"
#include "backends/can/transport.h"

namespace crane::can {
namespace {

using controller::IoStatus;

double Now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

int Fail(const std::string& check, const std::string& why) {
  fmt::print("probe: {} FAIL: {}\n", check, why);
  return 1;
}

// open: OpenTransport's socket, error filter and bind; a data frame and an
// injected error frame (the fault proxy's) from one socket reach the other as
// what they are; a missing interface is named.
int Open() {
  auto a = OpenTransport("vcan0");
  auto b = OpenTransport("vcan0");
  Encoder e;
  const Frame sent = e.Positions(0.4, 0.6, 3.0);
  a->Send(sent);
  Frame got;
  if (!b->Receive(got, 1.0)) return Fail("open", "a frame sent on vcan0 did not arrive within 1 s");
  if (got.kind != Kind::kData || got.id != sent.id || got.data != sent.data || got.len != 8) {
    return Fail("open", fmt::format("sent {:08X}, got kind {} id {:08X} len {}", sent.id, static_cast<int>(got.kind),
                                    got.id, got.len));
  }
  for (const Injection i : {Injection::kBusOff, Injection::kErrorPassive}) {
    a->Send(InjectedErrorFrame(i));
    Frame err;
    if (!b->Receive(err, 1.0)) return Fail("open", fmt::format("the {} error frame did not arrive", ToString(i)));
    if (err.kind != Kind::kError || err.id != InjectedErrorFrame(i).id) {
      return Fail("open", fmt::format("{}: got kind {} id {:08X}", ToString(i), static_cast<int>(err.kind), err.id));
    }
    fmt::print("probe: open: {} arrives as an error frame: {}\n", ToString(i), DescribeErrorFrame(err));
  }
  try {
    OpenTransport("vcan9");
    return Fail("open", "vcan9 (absent) opened");
  } catch (const crane::InputError& x) {
    if (std::string(x.what()).find("no such CAN interface") == std::string::npos) return Fail("open", x.what());
    fmt::print("probe: open: {}\n", x.what());
  }
  fmt::print("probe: open ok: socket, error filter, bind; data and error frames between two sockets\n");
  return 0;
}

// A CanCrane writing cycles on vcan0 (no handshake, nothing to read) until it
// faults: the cycle, the fault and the longest Write [s of wall time].
struct Outcome {
  int cycle = -1;
  std::string fault;
  double longest_write = 0;
};
Outcome WriteUntilFault(Transport& bus, int cycles) {
  CanCrane crane(bus, 0.01, test::DefaultCanSafety());
  crane.Configure(0.0);
  crane.Activate(0.0);
  Outcome o;
  for (int k = 0; k < cycles && o.cycle < 0; ++k) {
    controller::ValveCommand c;
    c.u = {0.1, 0.1, 0.1};
    const double t0 = Now();
    const IoStatus s = crane.Write(k * 0.01, 0.01, c);
    o.longest_write = std::max(o.longest_write, Now() - t0);
    if (s == IoStatus::kFault) o.cycle = k, o.fault = crane.fault();
  }
  return o;
}

// The transmit queue full (a plugged qdisc holding txqueuelen frames): the
// send that finds it full faults in its cycle. 4 frames a cycle.
int Enobufs(int queue) {
  auto bus = OpenTransport("vcan0");
  const Outcome o = WriteUntilFault(*bus, 100);
  const int expect = queue / 4;  // frames 0 .. queue-1 fit; frame `queue` is in cycle queue / 4
  if (o.cycle != expect)
    return Fail("enobufs", fmt::format("expected a fault in cycle {}, got {} ({})", expect, o.cycle, o.fault));
  if (o.fault.find("No buffer space available") == std::string::npos) return Fail("enobufs", o.fault);
  fmt::print("probe: enobufs ok: txqueuelen {}: fault in cycle {}: {}; longest write {:.3f} ms\n", queue, o.cycle,
             o.fault, o.longest_write * 1e3);
  return 0;
}

// A long queue that does not move: the socket's send buffer fills; the send
// waits kSendTimeoutS for room, then faults (a blocking socket waits forever).
int Eagain() {
  auto bus = OpenTransport("vcan0");
  const Outcome o = WriteUntilFault(*bus, 100000);
  if (o.cycle < 0) return Fail("eagain", "100000 cycles written into a plugged queue without a fault");
  if (o.fault.find("EAGAIN") == std::string::npos) return Fail("eagain", o.fault);
  // Bounds, not a timing figure: the faulting write waited at least the bound, and did not hang.
  if (o.longest_write < kSendTimeoutS)
    return Fail("eagain", fmt::format("gave up after {:.3f} ms", o.longest_write * 1e3));
  if (o.longest_write > 1.0) return Fail("eagain", fmt::format("a write took {:.3f} s", o.longest_write));
  fmt::print("probe: eagain ok: fault in cycle {} ({} frames queued): {}; longest write {:.3f} ms\n", o.cycle,
             4 * o.cycle, o.fault, o.longest_write * 1e3);
  return 0;
}

// The interface taken down under open sockets: the next send and the next
// receive fail with ENETDOWN, a CanCrane faults in that cycle.
int Down() {
  auto a = OpenTransport("vcan0");
  auto b = OpenTransport("vcan0");
  if (std::system("/sbin/ip link set vcan0 down") != 0) return Fail("down", "ip link set vcan0 down failed");
  Frame f;
  try {
    b->Receive(f, 1.0);
    return Fail("down", "a receive on a downed interface reported nothing");
  } catch (const TransportError& x) {
    if (std::string(x.what()).find("Network is down") == std::string::npos) return Fail("down", x.what());
    fmt::print("probe: down: receive: {}\n", x.what());
  }
  const Outcome o = WriteUntilFault(*a, 10);
  if (o.cycle != 0 || o.fault.find("Network is down") == std::string::npos) {
    return Fail("down", fmt::format("cycle {}: {}", o.cycle, o.fault));
  }
  fmt::print("probe: down ok: fault in cycle 0: {}\n", o.fault);
  return 0;
}

}  // namespace
}  // namespace crane::can

int main(int argc, char** argv) {
  const std::string what = argc > 1 ? argv[1] : "";
  try {
    if (what == "open") return crane::can::Open();
    if (what == "enobufs" && argc > 2) return crane::can::Enobufs(std::atoi(argv[2]));
    if (what == "eagain") return crane::can::Eagain();
    if (what == "down") return crane::can::Down();
  } catch (const std::exception& e) {
    fmt::print("probe: {} FAIL: {}\n", what, e.what());
    return 1;
  }
  fmt::print(stderr, "usage: can_vm_probe open | enobufs TXQUEUELEN | eagain | down\n");
  return 2;
}
