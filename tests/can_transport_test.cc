// The SocketCAN transport's reading, writing and error-frame handling without
// a kernel CAN: the same class on one end of a socketpair(AF_UNIX,
// SOCK_SEQPACKET) carrying struct can_frame, the test writing raw frames
// (and broken ones) on the other end.
#include <gtest/gtest.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <fcntl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "backends/can/can_crane.h"
#include "tests/can_safety.h"
#include "backends/can/fault_proxy.h"
#include "backends/can/transport.h"

namespace crane::can {
namespace {

using controller::IoStatus;

can_frame Wire(const Frame& f) {
  can_frame w{};
  w.can_id = f.id | CAN_EFF_FLAG;
  w.can_dlc = f.len;
  std::memcpy(w.data, f.data.data(), 8);
  return w;
}

class Pair : public ::testing::Test {
 protected:
  void SetUp() override {
    int fds[2];
    ASSERT_EQ(socketpair(AF_UNIX, SOCK_SEQPACKET, 0, fds), 0);
    bus_ = AdoptSocketCanFd(fds[0], "pair0");
    peer_ = fds[1];
  }
  void TearDown() override {
    if (peer_ >= 0) close(peer_);
  }
  void Inject(const void* p, size_t n) { ASSERT_EQ(write(peer_, p, n), static_cast<ssize_t>(n)); }
  void Inject(const can_frame& w) { Inject(&w, sizeof w); }
  Frame Next() {
    Frame f;
    EXPECT_TRUE(bus_->Receive(f, 0.5)) << "nothing arrived";
    EXPECT_LE(f.len, 8) << "a frame never has more than 8 data bytes";
    return f;
  }
  std::unique_ptr<Transport> bus_;
  int peer_ = -1;
};

TEST_F(Pair, DataFramesBothWays) {
  Encoder e;
  const Frame out = e.Positions(0.4, 0.6, 3.0);
  bus_->Send(out);
  can_frame w{};
  ASSERT_EQ(read(peer_, &w, sizeof w), 16);
  EXPECT_EQ(w.can_id, out.id | CAN_EFF_FLAG);
  EXPECT_EQ(w.can_dlc, 8);
  EXPECT_EQ(std::memcmp(w.data, out.data.data(), 8), 0);
  Inject(w);
  const Frame in = Next();
  EXPECT_EQ(in.kind, Kind::kData);
  EXPECT_TRUE(in.extended);
  EXPECT_EQ(in.id, out.id);
  EXPECT_EQ(in.len, 8);
  EXPECT_EQ(in.data, out.data);
  Decoder d;
  Signals s;
  EXPECT_EQ(d.Decode(in, s), Error::kNone);
  EXPECT_NEAR(s.x_main, 0.4, 2e-5);
  Frame none;
  EXPECT_FALSE(bus_->Receive(none, 0.0)) << "nothing more";
  // A zero-length data frame is a frame (and the decoder's length check rejects it).
  can_frame empty = w;
  empty.can_dlc = 0;
  Inject(empty);
  const Frame z = Next();
  EXPECT_EQ(z.kind, Kind::kData);
  EXPECT_EQ(z.len, 0);
  EXPECT_EQ(d.Decode(z, s), Error::kLength);
  EXPECT_EQ(CandumpLine(0.5, "pair0", z), "(0.500000) pair0 0CFF1013#");
}

TEST_F(Pair, LengthsAboveEightAndShortOrLongReadsAreMalformed) {
  Decoder d;
  Signals s;
  for (int dlc : {9, 15, 16, 255}) {
    can_frame w{};
    w.can_id = kPositions | CAN_EFF_FLAG;
    w.can_dlc = static_cast<uint8_t>(dlc);
    std::memset(w.data, 0xAA, 8);
    Inject(w);
    const Frame f = Next();
    EXPECT_EQ(f.kind, Kind::kMalformed) << dlc;
    EXPECT_EQ(f.dlc, dlc);
    EXPECT_EQ(f.len, 8) << "the struct's 8 bytes, no more";
    EXPECT_EQ(d.Decode(f, s), Error::kMalformed);
    const std::string line = CandumpLine(1.0, "pair0", f);
    EXPECT_EQ(line, "# (1.000000) pair0 malformed: length field " + std::to_string(dlc) +
                        " exceeds 8; id 0CFF1013, length field " + std::to_string(dlc) + ", data AAAAAAAAAAAAAAAA");
  }
  const uint8_t bytes[24] = {0x13, 0x10, 0xFF, 0x8C, 8, 0, 0, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16};
  for (int n : {1, 4, 5, 8, 12, 15}) {
    Inject(bytes, n);
    const Frame f = Next();
    EXPECT_EQ(f.kind, Kind::kMalformed) << n;
    EXPECT_EQ(f.received, n);
    EXPECT_EQ(f.len, n > 8 ? n - 8 : 0) << "only the data bytes that arrived";
    EXPECT_EQ(d.Decode(f, s), Error::kMalformed);
    EXPECT_NE(DescribeMalformed(f).find("a " + std::to_string(n) + "-byte read"), std::string::npos)
        << DescribeMalformed(f);
  }
  Inject(bytes, 24);  // a longer message (a CAN FD frame, say) is one malformed frame, not cut to 16
  const Frame longer = Next();
  EXPECT_EQ(longer.kind, Kind::kMalformed);
  EXPECT_EQ(longer.received, 17);
  EXPECT_NE(DescribeMalformed(longer).find("longer than 16 bytes"), std::string::npos);
  EXPECT_EQ(d.Decode(longer, s), Error::kMalformed);
  EXPECT_EQ(d.count(Error::kMalformed), 4 + 6 + 1);
  Frame none;
  EXPECT_FALSE(bus_->Receive(none, 0.0));
}

TEST_F(Pair, ErrorRemoteAndStandardFrames) {
  struct Case {
    uint32_t cls;
    int byte;
    uint8_t detail;
    const char* expect;
  };
  for (const Case& c : {Case{CAN_ERR_BUSOFF, 0, 0, "bus-off"},
                        Case{CAN_ERR_CRTL, 1, CAN_ERR_CRTL_RX_PASSIVE, "controller problem (RX error passive)"},
                        Case{CAN_ERR_PROT, 2, CAN_ERR_PROT_STUFF, "protocol violation (stuff)"},
                        Case{CAN_ERR_ACK, 0, 0, "ACK error"}, Case{CAN_ERR_BUSERROR, 0, 0, "bus error"},
                        Case{CAN_ERR_TX_TIMEOUT, 0, 0, "TX timeout"}}) {
    can_frame w{};
    w.can_id = CAN_ERR_FLAG | c.cls;
    w.can_dlc = CAN_ERR_DLC;
    w.data[c.byte] = c.detail;
    Inject(w);
    const Frame f = Next();
    EXPECT_EQ(f.kind, Kind::kError);
    EXPECT_EQ(f.id, c.cls);
    EXPECT_NE(DescribeErrorFrame(f).find(c.expect), std::string::npos) << DescribeErrorFrame(f);
    Decoder d;
    Signals s;
    EXPECT_EQ(d.Decode(f, s), Error::kErrorFrame);
  }
  can_frame busoff{};
  busoff.can_id = CAN_ERR_FLAG | CAN_ERR_BUSOFF;
  busoff.can_dlc = CAN_ERR_DLC;
  Inject(busoff);
  EXPECT_EQ(CandumpLine(2.0, "pair0", Next()), "(2.000000) pair0 20000040#0000000000000000") << "candump's notation";

  can_frame rtr{};
  rtr.can_id = kPositions | CAN_EFF_FLAG | CAN_RTR_FLAG;
  rtr.can_dlc = 8;
  Inject(rtr);
  const Frame r = Next();
  EXPECT_EQ(r.kind, Kind::kRemote);
  EXPECT_TRUE(r.extended);
  EXPECT_EQ(r.id, kPositions);
  EXPECT_EQ(CandumpLine(2.0, "pair0", r), "(2.000000) pair0 0CFF1013#R8");
  can_frame sff{};
  sff.can_id = 0x123;
  sff.can_dlc = 2;
  sff.data[0] = 1, sff.data[1] = 2;
  Inject(sff);
  const Frame st = Next();
  EXPECT_EQ(st.kind, Kind::kData);
  EXPECT_FALSE(st.extended);
  EXPECT_EQ(st.id, 0x123u);
  EXPECT_EQ(CandumpLine(2.0, "pair0", st), "(2.000000) pair0 123#0102");
  Decoder d;
  Signals s;
  EXPECT_EQ(d.Decode(r, s), Error::kForeign);
  EXPECT_EQ(d.Decode(st, s), Error::kForeign);
  // The transport writes what it is given the same way.
  Frame e;
  e.kind = Kind::kError;
  e.id = kErrBusOff;
  e.len = 8;
  bus_->Send(e);
  can_frame w{};
  ASSERT_EQ(read(peer_, &w, sizeof w), 16);
  EXPECT_EQ(w.can_id, CAN_ERR_FLAG | CAN_ERR_BUSOFF);
}

// CanCrane over the SocketCAN code: a bus-off error frame faults that very
// cycle, the commands sent in it are neutral and the heartbeat says Fault.
TEST_F(Pair, CanCraneFaultsOnTheFirstErrorFrame) {
  std::FILE* log = std::tmpfile();
  ASSERT_TRUE(log);
  CanCrane crane(*bus_, 0.01, test::DefaultCanSafety(), log);
  ASSERT_EQ(crane.Configure(0.0), IoStatus::kOk);
  ASSERT_EQ(crane.Activate(0.0), IoStatus::kOk);
  Encoder ecu;
  Decoder seen;
  auto ecu_sends = [&] {
    Inject(Wire(ecu.Positions(0.4, 0.6, 3.0)));
    Inject(Wire(ecu.PressuresMainKnuckle(130e5, 10e5, 116e5, 10e5)));
    Inject(Wire(ecu.PressuresTelescope(20e5, 22e5)));
    Inject(Wire(ecu.EcuStatus(Ecu::kReady, 0)));
  };
  auto cycle = [&](int k) {
    controller::CraneState st;
    const IoStatus r = crane.Read(k * 0.01, 0.01, st);
    controller::ValveCommand c;
    c.u = {0.5, -0.5, 0.5};
    crane.Write(k * 0.01, 0.01, c);
    Signals s;
    for (int i = 0; i < 4; ++i) {
      can_frame w{};
      EXPECT_EQ(read(peer_, &w, sizeof w), 16);
      Frame f;
      f.id = w.can_id & CAN_EFF_MASK;
      f.len = w.can_dlc;
      std::memcpy(f.data.data(), w.data, 8);
      EXPECT_EQ(seen.Decode(f, s), Error::kNone);
    }
    return std::make_pair(r, s);
  };
  ecu_sends();
  auto [ok, s0] = cycle(0);
  ASSERT_EQ(ok, IoStatus::kOk) << crane.fault();
  EXPECT_NEAR(s0.valve[0], 0.5, 1e-4);
  ecu_sends();
  can_frame busoff{};
  busoff.can_id = CAN_ERR_FLAG | CAN_ERR_BUSOFF;
  busoff.can_dlc = CAN_ERR_DLC;
  Inject(busoff);
  auto [fault, s1] = cycle(1);
  EXPECT_EQ(fault, IoStatus::kFault);
  EXPECT_NE(crane.fault().find("t = 0.01 s: error frame: bus-off"), std::string::npos) << crane.fault();
  EXPECT_EQ(s1.valve[0], 0.0);
  EXPECT_EQ(s1.valve[1], 0.0);
  EXPECT_EQ(s1.controller, Controller::kFault);
  // The log has the error frame in candump's notation and the reason after it.
  std::rewind(log);
  std::string text;
  char buf[256];
  while (std::fgets(buf, sizeof buf, log)) text += buf;
  std::fclose(log);
  EXPECT_NE(text.find("(0.010000) pair0 20000040#0000000000000000\n# rejected: error frame: bus-off\n"),
            std::string::npos)
      << text;
}

}  // namespace
}  // namespace crane::can

namespace crane::can {
namespace {

// Nothing blocks: the descriptor is non-blocking, a full queue is waited for
// at most kSendTimeoutS and then is a TransportError naming EAGAIN; with room
// again, sends go on. (A blocking descriptor would wait here forever.)
TEST_F(Pair, AFullQueueIsAnErrorAfterTheBoundNotAHang) {
  EXPECT_TRUE(fcntl(bus_->fd(), F_GETFL) & O_NONBLOCK);
  Encoder e;
  long sent = 0;
  std::string error;
  try {
    for (; sent < 1000000; ++sent) bus_->Send(e.Positions(0.4, 0.6, 3.0));
  } catch (const TransportError& x) {
    error = x.what();
  }
  EXPECT_GT(sent, 0);
  EXPECT_LT(sent, 1000000) << "a million frames into a socketpair nobody reads";
  EXPECT_NE(error.find("pair0: send failed: the socket's queue stayed full for 2 ms (EAGAIN"), std::string::npos)
      << error;
  can_frame w{};
  ASSERT_EQ(read(peer_, &w, sizeof w), 16);
  EXPECT_NO_THROW(bus_->Send(e.Positions(0.4, 0.6, 3.0))) << "room for one frame again";
  std::printf("[ figures  ] %ld frames queued before EAGAIN\n", sent);
}

// The peer gone: the send fails at once (EPIPE, no SIGPIPE), naming the interface.
TEST_F(Pair, APeerGoneIsAnErrorNotASignal) {
  close(peer_);
  peer_ = -1;
  Encoder e;
  try {
    bus_->Send(e.Positions(0.4, 0.6, 3.0));
    ADD_FAILURE() << "a send to a closed peer succeeded";
  } catch (const TransportError& x) {
    EXPECT_NE(std::string(x.what()).find("pair0: send failed: Broken pipe"), std::string::npos) << x.what();
  }
}

// The ECU's pace in real time: the fake ECU's sets, stamped with its own
// cycle, against CanCrane's reads at controller time k * 10 ms.
class Pace : public Pair {
 protected:
  void SetUp() override {
    Pair::SetUp();
    crane_ = std::make_unique<CanCrane>(*bus_, 0.01, test::DefaultCanSafety());
    Rearm();
  }
  // A fresh start: the operator's reset, configured and active.
  void Rearm() {
    crane_->Reset();
    ASSERT_EQ(crane_->Configure(0.0), IoStatus::kOk);
    ASSERT_EQ(crane_->Activate(0.0), IoStatus::kOk);
  }
  void Set(uint16_t cycle) {
    Inject(Wire(ecu_.Positions(0.4, 0.6, 3.0)));
    Inject(Wire(ecu_.PressuresMainKnuckle(130e5, 10e5, 116e5, 10e5)));
    Inject(Wire(ecu_.PressuresTelescope(20e5, 22e5)));
    Inject(Wire(ecu_.EcuStatus(Ecu::kReady, 0, cycle)));
  }
  // Reads cycles 0 .. n-1, the ECU sending the sets sets(k) names before read k; the first faulted cycle or -1.
  int Run(int n, const std::function<std::vector<uint16_t>(int)>& sets) {
    for (int k = 0; k < n; ++k) {
      for (const uint16_t c : sets(k)) Set(c);
      controller::CraneState st;
      if (crane_->Read(k * 0.01, 0.01, st) == IoStatus::kFault) return k;
      crane_->Write(k * 0.01, 0.01, {});
      for (int i = 0; i < 4; ++i) {
        can_frame w{};
        EXPECT_EQ(read(peer_, &w, sizeof w), 16);
      }
    }
    return -1;
  }
  Encoder ecu_;
  std::unique_ptr<CanCrane> crane_;
};

// An ECU at 0.3x: a set every 3.3 cycles keeps the 3-cycle sensor timeout
// quiet; its cycle field falls behind by 0.7 a cycle: a fault at cycle 7,
// the set of ECU cycle 2 five cycles behind.
TEST_F(Pace, AnEcuAtAThirdOfOurSpeedFaultsWithinSevenCycles) {
  const int at = Run(200, [](int k) {
    if (k > 0 && (3 * k) / 10 == (3 * (k - 1)) / 10) return std::vector<uint16_t>{};
    return std::vector<uint16_t>{static_cast<uint16_t>(100 + (3 * k) / 10)};
  });
  EXPECT_EQ(at, 7) << crane_->fault();
  EXPECT_NE(crane_->fault().find("t = 0.07 s: the crane ECU lags: its sensor set of cycle 102 came at our cycle 7, 5 "
                                 "cycles behind the pace it kept (more than 3)"),
            std::string::npos)
      << crane_->fault();
}

// What a real-time pair does on a busy machine is not a fault: a set a cycle
// late now and then, two sets in one read, a start far from our cycle and the
// 16-bit wrap of both counters; nor is an ECU ahead.
TEST_F(Pace, JitterOffsetAndWrapAreNotFaults) {
  EXPECT_EQ(Run(300,
                [](int k) {
                  const auto c = [](int j) { return static_cast<uint16_t>(65400 + j); };  // wraps at k = 136
                  if (k % 10 == 5) return std::vector<uint16_t>{};                    // late ...
                  if (k % 10 == 6) return std::vector<uint16_t>{c(k - 1), c(k)};      // ... and caught up
                  if (k % 17 == 3) return std::vector<uint16_t>{c(k - 1)};            // one cycle behind
                  return std::vector<uint16_t>{c(k)};
                }),
            -1)
      << crane_->fault();
  Rearm();
  EXPECT_EQ(Run(100, [](int k) { return std::vector<uint16_t>{static_cast<uint16_t>(3 * k)}; }), -1)
      << crane_->fault();
}

// The fault proxy's error frames, as CanCrane sees them: a fault naming them.
TEST_F(Pace, InjectedErrorFramesFault) {
  for (const Injection i : {Injection::kBusOff, Injection::kErrorPassive}) {
    Rearm();
    const Frame e = InjectedErrorFrame(i);
    can_frame w{};
    w.can_id = CAN_ERR_FLAG | e.id;
    w.can_dlc = e.len;
    std::memcpy(w.data, e.data.data(), 8);
    Inject(w);
    EXPECT_EQ(Run(1, [](int) { return std::vector<uint16_t>{0}; }), 0);
    const char* expect = i == Injection::kBusOff ? "error frame: bus-off"
                                                 : "error frame: controller problem (RX error passive, TX error "
                                                   "passive), error counters TX 128 RX 128";
    EXPECT_NE(crane_->fault().find(expect), std::string::npos) << crane_->fault();
  }
  EXPECT_THROW(ParseInjection("bus-off@ecu:4"), InputError) << "an error frame is the controller's interface's";
  EXPECT_EQ(ParseInjection("error-passive@400").kind, Injection::kErrorPassive);
}

}  // namespace
}  // namespace crane::can
