// The controller's CAN backend on bad traffic from a fake crane ECU (tests/can_bus_fixture.h):
// garbage, implausible sensors, error frames and malformed frames fault within the cycle naming
// why; foreign traffic is counted, not a fault; every rejected frame is logged as received.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "backends/can/can_crane.h"
#include "backends/can/transport.h"
#include "tests/can_bus_fixture.h"
#include "tests/can_safety.h"
#include "tests/test_files.h"

namespace crane::can {
namespace {

using controller::IoStatus;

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
  EXPECT_NE(
      text.find(fmt::format("# (0.010000) {} malformed: length field 255 exceeds 8; id 0CFF1313, length field 255, "
                            "data {}\n",
                            iface, hex(longer, 8))),
      std::string::npos)
      << text;
  EXPECT_NE(
      text.find(fmt::format("(0.010000) {} 20000040#0000000000000000\n# rejected: error frame: bus-off\n", iface)),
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

}  // namespace
}  // namespace crane::can
