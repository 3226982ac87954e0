// The controller's CAN backend and its safety rules, against a fake crane
// ECU on the other end of a loopback UDP "bus" (this kernel has no CAN).
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <fmt/format.h>

#include <cstdio>
#include <random>
#include <vector>

#include "backends/can/can_crane.h"
#include "tests/can_safety.h"
#include "tests/test_files.h"
#include "backends/can/transport.h"

namespace crane::can {
namespace {

using controller::IoStatus;

class Bus : public ::testing::Test {
 protected:
  void SetUp() override {
    std::mt19937 rng(static_cast<unsigned>(getpid()));
    for (int attempt = 0; attempt < 50 && !ecu_side_; ++attempt) {  // ports another test may hold
      const int port = 30000 + 2 * static_cast<int>(rng() % 10000);
      try {
        controller_side_ = OpenTransport(fmt::format("udp:{}:{}", port, port + 1));
        ecu_side_ = OpenTransport(fmt::format("udp:{}:{}", port + 1, port));
        port_ = port;
      } catch (const InputError&) {  // a port another test holds: cannot bind
        controller_side_.reset();
        ecu_side_.reset();
      }
    }
    ASSERT_TRUE(ecu_side_) << "no free loopback ports";
    crane_ = std::make_unique<CanCrane>(*controller_side_, test::DefaultCanOptions());
    Arm();
  }
  // Configured and active (no handshake in these tests: the fake ECU speaks when told).
  void Arm() {
    ASSERT_EQ(crane_->Configure(0.0), IoStatus::kOk) << crane_->fault();
    ASSERT_EQ(crane_->Activate(0.0), IoStatus::kOk) << crane_->fault();
  }
  // The operator's reset after a fault, then armed again.
  void Rearm() {
    crane_->Reset();
    Arm();
  }
  // The ECU's frames for one cycle, its status stamped with the ECU's own cycle (one more per set, as a
  // real-time ECU keeping pace).
  void EcuSends(double xm = 0.4, double pa = 130e5) {
    ecu_side_->Send(ecu_.Positions(xm, 0.6, 3.0));
    ecu_side_->Send(ecu_.PressuresMainKnuckle(pa, 10e5, 116e5, 10e5));
    ecu_side_->Send(ecu_.PressuresTelescope(20e5, 22e5));
    ecu_side_->Send(ecu_.EcuStatus(Ecu::kReady, 0, ecu_cycle_++));
  }
  // What the ECU receives after a controller write.
  Signals EcuReceives() {
    Signals s;
    Frame f;
    while (ecu_side_->Receive(f, 0.05)) {
      if (ecu_decoder_.Decode(f, s) != Error::kNone) ADD_FAILURE() << "the ECU rejected a controller frame";
      if (f.id == kHeartbeat) break;
    }
    return s;
  }
  IoStatus Cycle(int k, double u = 0.5) {
    controller::CraneState st;
    const IoStatus r = crane_->Read(k * 0.01, 0.01, st);
    state_ = st;
    controller::ValveCommand c;
    c.u = {u, -u, u};
    crane_->Write(k * 0.01, 0.01, c);
    return r;
  }
  // Raw bytes as one datagram to the controller's port (what no Frame can say: a short read).
  void SendRaw(const void* p, size_t n) {
    const int fd = socket(AF_INET, SOCK_DGRAM, 0);
    ASSERT_GE(fd, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    a.sin_port = htons(static_cast<uint16_t>(port_));
    EXPECT_EQ(sendto(fd, p, n, 0, reinterpret_cast<sockaddr*>(&a), sizeof a), static_cast<ssize_t>(n));
    close(fd);
  }
  static Frame ErrorFrame(uint32_t cls, int byte = 0, uint8_t detail = 0) {
    Frame f;
    f.kind = Kind::kError;
    f.id = cls;
    f.len = 8;
    f.data[byte] = detail;
    return f;
  }
  // Runs cycles with the ECU's frames until the crane is steady (a fresh start after Reset).
  void Steady(int& k) {
    EcuReceives();
    EcuSends();
    ASSERT_EQ(Cycle(k++), IoStatus::kOk) << crane_->fault();
    EcuReceives();
  }
  int port_ = 0;
  std::unique_ptr<Transport> controller_side_, ecu_side_;
  std::unique_ptr<CanCrane> crane_;
  Encoder ecu_;
  uint16_t ecu_cycle_ = 0;
  Decoder ecu_decoder_;
  controller::CraneState state_;
};

TEST_F(Bus, SensorsInCommandsOut) {
  EcuSends(0.42, 133e5);
  EXPECT_EQ(Cycle(0, 0.5), IoStatus::kOk) << crane_->fault();
  EXPECT_NEAR(state_.position[0], 0.42, 2e-5);
  EXPECT_NEAR(state_.p_a[0], 133e5, 0.1e5);
  EXPECT_NEAR(state_.p_b[2], 22e5, 0.01e5);
  const Signals s = EcuReceives();
  EXPECT_NEAR(s.valve[0], 0.5, 1e-4);
  EXPECT_NEAR(s.valve[1], -0.5, 1e-4);
  EXPECT_EQ(s.controller, Controller::kRunning);
}

TEST_F(Bus, SilentCraneGoesNeutralWithinOneCycleAndStaysLatched) {
  for (int k = 0; k < 5; ++k) {
    EcuSends();
    ASSERT_EQ(Cycle(k), IoStatus::kOk) << crane_->fault();
    EcuReceives();
  }
  // The crane falls silent: cycles 5, 6, 7 are within the allowance, 8 is not.
  int faulted_at = -1;
  for (int k = 5; k < 12 && faulted_at < 0; ++k) {
    if (Cycle(k) == IoStatus::kFault) faulted_at = k;
    const Signals s = EcuReceives();
    if (faulted_at >= 0) {
      EXPECT_EQ(s.valve[0], 0.0) << "neutral in the same cycle the fault is seen";
      EXPECT_EQ(s.controller, Controller::kFault);
    }
  }
  EXPECT_EQ(faulted_at, 8);
  EXPECT_NE(crane_->fault().find("no sensor frame for more than 3 cycles"), std::string::npos) << crane_->fault();
  // Latched: frames resume, commands stay neutral until an explicit reset.
  EcuSends();
  EXPECT_EQ(Cycle(12), IoStatus::kFault);
  EXPECT_EQ(EcuReceives().valve[0], 0.0);
  Rearm();
  EcuSends();
  EXPECT_EQ(Cycle(13), IoStatus::kOk) << crane_->fault();
  EXPECT_NEAR(EcuReceives().valve[0], 0.5, 1e-4);
}

// The plausible ranges are the deploy configuration's (a scenario's deploy block, through
// runtime::CanSafety), not the CAN layer's: a shorter main stroke there faults a reading the
// default accepts, a longer one accepts a reading the default faults.
TEST_F(Bus, TheDeployConfigurationsStrokesAreWhatTheSafetyCheckAccepts) {
  const std::string dir = test::Dir("can_crane_ranges");
  auto with_main_max = [&](double max) {
    const std::string yaml = fmt::format("name: ranges\npath:\n  from: [0.395, 0.6151, 4.168]\n"
                                         "deploy:\n  position_max: [{}, 0.82, 8.96]\n", max);
    const auto sc = scenario::LoadScenario(test::Write(dir, fmt::format("max{}.yaml", max), yaml));
    EXPECT_EQ(sc.deploy.position_max[0], max);
    crane_ = std::make_unique<CanCrane>(*controller_side_, 0.01, runtime::CanSafety(sc.deploy));
    ecu_decoder_.Resync();  // a new controller: its counters start afresh
    Arm();
  };
  int k = 0;
  Steady(k);  // the default configuration: the main cylinder at 0.4 m is plausible
  EcuSends(1.2);
  EXPECT_EQ(Cycle(k++), IoStatus::kFault) << "the default's main range ends at 0.78 m";
  EcuReceives();

  with_main_max(0.35);
  EcuSends(0.4);
  EXPECT_EQ(Cycle(k++), IoStatus::kFault);
  EXPECT_NE(crane_->fault().find("cylinder 0 at 0.4000 m is outside its plausible range [0.04, 0.35] m"),
            std::string::npos) << crane_->fault();
  EcuReceives();

  with_main_max(1.3);
  EcuSends(1.2);
  EXPECT_EQ(Cycle(k++), IoStatus::kOk) << crane_->fault();
  EcuReceives();

  // An empty range is refused where the CAN layer is made, naming the keys that give it.
  can::SafetyConfig empty = test::DefaultCanSafety();
  empty.x_max[2] = empty.x_min[2];
  try {
    CanCrane c(*controller_side_, 0.01, empty);
    ADD_FAILURE() << "an empty range was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("cylinder 2's plausible range [0.98, 0.98] m is empty"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("deploy.position_max"), std::string::npos) << e.what();
  }
}

TEST_F(Bus, GarbageFaultsAndImplausibleSensorsFault) {
  EcuSends();
  ASSERT_EQ(Cycle(0), IoStatus::kOk);
  EcuReceives();
  Frame junk = ecu_.Positions(0.4, 0.6, 3.0);
  junk.data[2] ^= 0x10;  // corrupted on the way
  ecu_side_->Send(junk);
  EXPECT_EQ(Cycle(1), IoStatus::kFault);
  EXPECT_NE(crane_->fault().find("checksum mismatch"), std::string::npos) << crane_->fault();
  EXPECT_EQ(EcuReceives().valve[0], 0.0);

  Rearm();
  EcuSends(1.2);  // the main cylinder reported 1.2 m: implausible
  EXPECT_EQ(Cycle(2), IoStatus::kFault);
  EXPECT_NE(crane_->fault().find("outside its plausible range"), std::string::npos) << crane_->fault();

  Rearm();
  EcuReceives();
  ecu_side_->Send(ecu_.EcuStatus(Ecu::kFault, 7));
  EcuSends();
  EXPECT_EQ(Cycle(3), IoStatus::kFault);
  EXPECT_NE(crane_->fault().find("ECU reports fault 7"), std::string::npos) << crane_->fault();
}

// Error frames (struct can_frame with CAN_ERR_FLAG, over UDP as over
// SocketCAN) fault in the cycle they arrive, naming the error class; the
// commands of that cycle are neutral.
TEST_F(Bus, ErrorFramesFaultWithinTheCycleNamingTheClass) {
  struct Case {
    Frame frame;
    const char* expect;
  };
  const Case cases[] = {{ErrorFrame(kErrBusOff), "error frame: bus-off"},
                        {ErrorFrame(kErrController, 1, 0x20), "error frame: controller problem (TX error passive)"},
                        {ErrorFrame(kErrProtocol, 2, 0x02), "error frame: protocol violation (form)"},
                        {ErrorFrame(kErrAck), "error frame: ACK error"},
                        {ErrorFrame(kErrBusError), "error frame: bus error"},
                        {ErrorFrame(kErrBusOff | kErrRestarted), "error frame: bus-off, controller restarted"}};
  int k = 0;
  for (const Case& c : cases) {
    Rearm();
    Steady(k);
    EcuSends();
    ecu_side_->Send(c.frame);
    EXPECT_EQ(Cycle(k), IoStatus::kFault) << c.expect;
    EXPECT_NE(crane_->fault().find(fmt::format("t = {:.2f} s: {}", k * 0.01, c.expect)), std::string::npos)
        << crane_->fault();
    const Signals s = EcuReceives();
    EXPECT_EQ(s.valve[0], 0.0) << "neutral in the cycle of the error frame";
    EXPECT_EQ(s.valve[2], 0.0);
    EXPECT_EQ(s.controller, Controller::kFault);
    ++k;
  }
  EXPECT_EQ(crane_->decoder().count(Error::kErrorFrame), 6);
}

// Malformed frames fault too: a length field above 8, a short datagram.
TEST_F(Bus, MalformedFramesFault) {
  int k = 0;
  Steady(k);
  Encoder other;  // not ecu_: its counters stay in step
  Frame f = other.Positions(0.4, 0.6, 3.0);
  f.kind = Kind::kMalformed;
  f.dlc = 15;
  EcuSends();
  ecu_side_->Send(f);
  EXPECT_EQ(Cycle(k++), IoStatus::kFault);
  EXPECT_NE(crane_->fault().find("malformed frame: "), std::string::npos) << crane_->fault();
  EXPECT_NE(crane_->fault().find("length field 15 exceeds 8"), std::string::npos) << crane_->fault();
  EXPECT_EQ(EcuReceives().valve[0], 0.0);
  Rearm();
  Steady(k);
  const uint8_t five[5] = {1, 2, 3, 4, 5};
  EcuSends();
  SendRaw(five, sizeof five);
  EXPECT_EQ(Cycle(k++), IoStatus::kFault);
  EXPECT_NE(crane_->fault().find("a 5-byte read, not 16"), std::string::npos) << crane_->fault();
}

// Remote frames, standard identifiers, unknown identifiers and lost
// arbitration are other traffic: counted, never a fault.
TEST_F(Bus, ForeignTrafficIsCountedNotAFault) {
  int k = 0;
  Steady(k);
  Frame rtr;
  rtr.kind = Kind::kRemote;
  rtr.id = kPositions;
  rtr.len = 8;
  Frame sff;
  sff.extended = false;
  sff.id = 0x123;
  sff.len = 8;
  Encoder other;
  Frame unknown = other.Positions(0.4, 0.6, 3.0);
  unknown.id = 0x18FEF100;
  for (int i = 0; i < 3; ++i) {
    EcuSends();
    ecu_side_->Send(rtr);
    ecu_side_->Send(sff);
    ecu_side_->Send(unknown);
    ecu_side_->Send(ErrorFrame(kErrLostArbitration, 0, 5));
    EXPECT_EQ(Cycle(k++), IoStatus::kOk) << crane_->fault();
    EcuReceives();
  }
  EXPECT_EQ(crane_->decoder().count(Error::kForeign), 6);
  EXPECT_EQ(crane_->decoder().count(Error::kUnknownId), 3);
  EXPECT_EQ(crane_->decoder().count(Error::kErrorFrame), 3);
}

// The candump log of a run with rejected frames: each frame as received
// (its real bytes, never more than 8) in candump's notation, the reason on a
// comment line after it, and every line reads back.
TEST_F(Bus, RejectedFramesAreLoggedAsReceivedWithTheReason) {
  std::FILE* log = std::tmpfile();
  ASSERT_TRUE(log);
  crane_ = std::make_unique<CanCrane>(*controller_side_, 0.01, test::DefaultCanSafety(), log);
  Arm();
  int k = 0;
  Steady(k);
  Frame junk = ecu_.Positions(0.4, 0.6, 3.0);
  junk.data[2] ^= 0x10;
  Frame six = ecu_.PressuresTelescope(20e5, 22e5);
  six.len = 6;
  Frame longer = ecu_.EcuStatus(Ecu::kReady, 0);
  longer.kind = Kind::kMalformed;
  longer.dlc = 255;  // what the old code logged as 255 bytes
  ecu_side_->Send(junk);
  ecu_side_->Send(six);
  ecu_side_->Send(longer);
  ecu_side_->Send(ErrorFrame(kErrBusOff));
  EXPECT_EQ(Cycle(k++), IoStatus::kFault);
  std::rewind(log);
  std::vector<std::string> lines;
  char buf[1024];
  while (std::fgets(buf, sizeof buf, log)) lines.emplace_back(buf);
  std::fclose(log);
  std::string text;
  for (const auto& l : lines) text += l;
  auto hex = [](const Frame& f, int n) {
    std::string s;
    for (int i = 0; i < n; ++i) s += fmt::format("{:02X}", f.data[i]);
    return s;
  };
  const std::string iface = controller_side_->name();
  EXPECT_NE(text.find(fmt::format("(0.010000) {} 0CFF1013#{}\n# rejected: checksum mismatch\n", iface, hex(junk, 8))),
            std::string::npos)
      << text;
  EXPECT_NE(text.find(fmt::format("(0.010000) {} 0CFF1213#{}\n# rejected: wrong length\n", iface, hex(six, 6))),
            std::string::npos)
      << text;
  EXPECT_NE(text.find(fmt::format("# (0.010000) {} malformed: length field 255 exceeds 8; id 0CFF1313, length field 255, "
                                  "data {}\n",
                                  iface, hex(longer, 8))),
            std::string::npos)
      << text;
  EXPECT_NE(text.find(fmt::format("(0.010000) {} 20000040#0000000000000000\n# rejected: error frame: bus-off\n", iface)),
            std::string::npos)
      << text;
  for (const auto& l : lines) {
    EXPECT_LT(l.size(), 160u) << l;
    std::string line = l.substr(0, l.size() - 1), why, name;
    if (IsCandumpComment(line)) continue;
    double t = 0;
    Frame f;
    EXPECT_TRUE(ParseCandumpLine(line, t, name, f, why)) << line << ": " << why;
  }
}

// A bus that never runs dry (a babbling node, a loop on the link): Read
// stops after its bound and faults, instead of draining forever.
TEST(CanCraneBound, EndlessTrafficIsBoundedAndFaults) {
  struct Endless : Transport {
    long given = 0;
    std::string n = "endless";
    void Send(const Frame&) override {}
    bool Receive(Frame& f, double) override {
      f = Frame{};
      f.id = 0x18FEF100;  // not ours: no fault by itself
      f.len = 8;
      ++given;
      return true;
    }
    const std::string& name() const override { return n; }
  } bus;
  CanCrane crane(bus, test::DefaultCanOptions());
  crane.Configure(0.0);
  controller::CraneState st;
  EXPECT_EQ(crane.Read(0.0, 0.01, st), IoStatus::kFault);
  EXPECT_EQ(bus.given, CanCrane::kMaxFramesPerRead + 1);
  EXPECT_NE(crane.fault().find("more than 1000 frames in one cycle"), std::string::npos) << crane.fault();
}

TEST(Transport, BadSpecsAndMissingCanAreClearErrors) {
  EXPECT_THROW(OpenTransport("udp:1:x"), InputError);
  for (const char* bad : {"udp:99999999999999999999:1", "udp:1:2:3", "udp:+1:2", "udp: 1:2", "udp:1:-2", "udp:65536:1",
                          "udp:0:1", "udp::1", "udp:1:", "udp:1"}) {
    EXPECT_THROW(OpenTransport(bad), InputError) << bad;
  }
  EXPECT_THROW(OpenTransport(""), InputError);
  // An interface no machine has: the error path on every kernel (with CAN: "no such CAN interface";
  // without: "cannot open a SocketCAN socket ... this kernel has no CAN"), so the test neither skips
  // nor depends on whether a vcan0 exists.
  try {
    OpenTransport("nocrane7");
    ADD_FAILURE() << "opened a CAN interface named nocrane7";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("nocrane7"), std::string::npos) << what;
    EXPECT_TRUE(what.find("no such CAN interface") != std::string::npos || what.find("SocketCAN socket") != std::string::npos)
        << what;
    std::printf("[ figures  ] SocketCAN here: %s\n", what.c_str());
  }
}

}  // namespace
}  // namespace crane::can
