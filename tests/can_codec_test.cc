// The CAN codec: every signal round-trips at its range ends, and a receiver
// rejects (and counts) what it must not trust. With --vectors, prints frames
// for known values, which tests/can_cantools_check.py decodes with cantools.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "backends/can/codec.h"

namespace crane::can {
namespace {

TEST(CanCodec, EverySignalRoundTripsAtItsRangeEnds) {
  Encoder e;
  Decoder d;
  Signals s;
  for (double u : {-1.0, -0.5, 0.0, 3.0518509475997192e-5, 0.999, 1.0}) {
    for (int v = 0; v < 3; ++v) {
      ASSERT_EQ(d.Decode(e.ValveCommand(v, u), s), Error::kNone);
      EXPECT_NEAR(s.valve[v], u, 0.5 / 32767) << "valve " << v << " u " << u;
    }
  }
  // Commands beyond [-1, 1] are clamped, never wrapped.
  d.Decode(e.ValveCommand(0, 7.0), s);
  EXPECT_NEAR(s.valve[0], 1.0, 1e-9);
  d.Decode(e.ValveCommand(0, -7.0), s);
  EXPECT_NEAR(s.valve[0], -1.0, 1e-9);
  for (double x : {0.0, 0.06, 0.76, 1.3107}) {
    ASSERT_EQ(d.Decode(e.Positions(x, x, 10 * x), s), Error::kNone);
    EXPECT_NEAR(s.x_main, x, 1e-5);
    EXPECT_NEAR(s.x_knuckle, x, 1e-5);
    EXPECT_NEAR(s.x_telescope, 10 * x, 1e-4);
  }
  for (double bar : {-1.0, 0.0, 133.3, 250.0, 408.5}) {
    ASSERT_EQ(d.Decode(e.PressuresMainKnuckle(bar * 1e5, bar * 1e5, bar * 1e5, bar * 1e5), s), Error::kNone);
    for (int i = 0; i < 2; ++i) {
      EXPECT_NEAR(s.p_a[i], bar * 1e5, 0.05e5);
      EXPECT_NEAR(s.p_b[i], bar * 1e5, 0.05e5);
    }
  }
  for (double bar : {-1.0, 0.0, 245.6, 654.35}) {
    ASSERT_EQ(d.Decode(e.PressuresTelescope(bar * 1e5, bar * 1e5), s), Error::kNone);
    EXPECT_NEAR(s.p_a[2], bar * 1e5, 0.005e5);
  }
  uint16_t cycle = 0;
  for (auto st : {Controller::kInit, Controller::kRunning, Controller::kFault, Controller::kStopping}) {
    cycle = static_cast<uint16_t>(cycle * 7 + 40961);
    ASSERT_EQ(d.Decode(e.Heartbeat(st, cycle), s), Error::kNone);
    EXPECT_EQ(s.controller, st);
    EXPECT_EQ(s.controller_cycle, cycle);
  }
  for (auto st : {Ecu::kInit, Ecu::kReady, Ecu::kFault}) {
    cycle = static_cast<uint16_t>(cycle * 7 + 40961);
    ASSERT_EQ(d.Decode(e.EcuStatus(st, 255, cycle), s), Error::kNone);
    EXPECT_EQ(s.ecu, st);
    EXPECT_EQ(s.fault_code, 255);
    EXPECT_EQ(s.ecu_cycle, cycle);
  }
  EXPECT_EQ(d.rejected(), 0);
}

TEST(CanCodec, MalformedFramesAreCountedNeverTrusted) {
  Encoder e;
  Decoder d;
  Signals s;
  ASSERT_EQ(d.Decode(e.ValveCommand(0, 0.25), s), Error::kNone);
  // A flipped bit: checksum.
  Frame f = e.ValveCommand(0, 0.5);
  f.data[0] ^= 0x01;
  EXPECT_EQ(d.Decode(f, s), Error::kChecksum);
  EXPECT_NEAR(s.valve[0], 0.25, 1e-4) << "a rejected frame must not change the signals";
  // A skipped frame: counter jump (the corrupted one above was never counted in).
  e.ValveCommand(0, 0.1);
  EXPECT_EQ(d.Decode(e.ValveCommand(0, 0.6), s), Error::kCounter);
  EXPECT_EQ(d.Decode(e.ValveCommand(0, 0.6), s), Error::kNone);  // resynchronized
  // A stuck sender repeats its counter.
  Frame again = e.ValveCommand(0, 0.3);
  EXPECT_EQ(d.Decode(again, s), Error::kNone);
  EXPECT_EQ(d.Decode(again, s), Error::kCounter);
  // Wrong length, unknown identifier.
  Frame shortf = e.Positions(0.4, 0.6, 3.0);
  shortf.len = 6;
  EXPECT_EQ(d.Decode(shortf, s), Error::kLength);
  Frame other = shortf;
  other.id = 0x18FEF100;
  EXPECT_EQ(d.Decode(other, s), Error::kUnknownId);
  // A value outside the DBC's range, with a valid checksum: state 7.
  Frame bad = e.Heartbeat(Controller::kRunning);
  bad.data[0] = (bad.data[0] & 0xF0) | 7;
  bad.data[7] = Checksum(bad.data.data(), 0x20);
  EXPECT_EQ(d.Decode(bad, s), Error::kRange);
  EXPECT_EQ(d.count(Error::kChecksum), 1);
  EXPECT_EQ(d.count(Error::kCounter), 2);
  EXPECT_EQ(d.count(Error::kLength), 1);
  EXPECT_EQ(d.count(Error::kUnknownId), 1);
  EXPECT_EQ(d.count(Error::kRange), 1);
}

TEST(CanCodec, ChecksumIsSaeJ1850AndCandumpLinesAreCandumps) {
  // An independent CRC-8 SAE J1850, checked on the standard check value
  // ("123456789" -> 0x4B); Checksum covers bytes 0-6 and the data id.
  auto crc = [](const uint8_t* p, int n) {
    uint8_t c = 0xFF;
    for (int i = 0; i < n; ++i) {
      c ^= p[i];
      for (int b = 0; b < 8; ++b) c = (c & 0x80) ? static_cast<uint8_t>((c << 1) ^ 0x1D) : static_cast<uint8_t>(c << 1);
    }
    return static_cast<uint8_t>(c ^ 0xFF);
  };
  const uint8_t nine[9] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  EXPECT_EQ(crc(nine, 9), 0x4B);
  const uint8_t data[8] = {'1', '2', '3', '4', '5', '6', '7', 0};
  EXPECT_EQ(Checksum(data, '8'), crc(nine, 8));
  Frame f;
  f.id = kValveCommand[0];
  f.len = 3;
  f.data = {0x01, 0xAB, 0xFF};
  EXPECT_EQ(CandumpLine(1700000000.5, "can0", f), "(1700000000.500000) can0 0CFE3027#01ABFF");
}

// Every kind of frame reads back from its own candump line; no line has more
// than 8 data bytes, whatever the frame's length field said.
TEST(CanCodec, CandumpLinesOfEveryKindReadBack) {
  Encoder e;
  std::vector<Frame> frames;
  frames.push_back(e.Positions(0.4, 0.6, 3.0));
  Frame empty;
  empty.id = kEcuStatus;
  frames.push_back(empty);  // DLC 0: "0CFF1313#"
  Frame sff;
  sff.extended = false;
  sff.id = 0x7FF;
  sff.len = 2;
  sff.data = {0xDE, 0xAD};
  frames.push_back(sff);
  Frame rtr;
  rtr.kind = Kind::kRemote;
  rtr.id = kPositions;
  rtr.len = 8;
  frames.push_back(rtr);
  Frame rtr0 = rtr;
  rtr0.len = 0;
  frames.push_back(rtr0);
  Frame err;
  err.kind = Kind::kError;
  err.id = kErrProtocol | kErrBusError;
  err.len = 8;
  err.data[2] = 0x04;
  frames.push_back(err);
  for (const Frame& f : frames) {
    const std::string line = CandumpLine(12.5, "can0", f);
    double t = 0;
    std::string iface, why;
    Frame g;
    ASSERT_TRUE(ParseCandumpLine(line, t, iface, g, why)) << line << ": " << why;
    EXPECT_EQ(t, 12.5);
    EXPECT_EQ(iface, "can0");
    EXPECT_EQ(g.kind, f.kind) << line;
    EXPECT_EQ(g.extended, f.extended) << line;
    EXPECT_EQ(g.id, f.id) << line;
    EXPECT_EQ(g.len, f.len) << line;
    if (f.kind != Kind::kRemote) {
      EXPECT_EQ(g.data, f.data) << line;
    }
  }
  EXPECT_EQ(CandumpLine(1, "can0", err), "(1.000000) can0 20000088#0000040000000000");
  EXPECT_EQ(DescribeErrorFrame(err), "protocol violation (stuff), bus error");
  // A length field the transport let through unchecked still prints 8 bytes at most.
  Frame wild = e.Positions(0.4, 0.6, 3.0);
  wild.len = 0xFF;
  EXPECT_EQ(CandumpLine(1, "can0", wild).size(), std::string("(1.000000) can0 0CFF1013#").size() + 16);
  // Malformed frames are a comment that reads back as one, with its reason.
  Frame bad;
  bad.kind = Kind::kMalformed;
  bad.id = kPositions;
  bad.dlc = 13;
  bad.len = 8;
  const std::string line = CandumpLine(2, "can0", bad);
  EXPECT_EQ(
      line,
      "# (2.000000) can0 malformed: length field 13 exceeds 8; id 0CFF1013, length field 13, data 0000000000000000");
  EXPECT_FALSE(IsCandumpComment(line));
  EXPECT_TRUE(IsCandumpComment("# rejected: checksum mismatch"));
  double t = 0;
  std::string iface, why;
  Frame g;
  ASSERT_TRUE(ParseCandumpLine(line, t, iface, g, why)) << why;
  EXPECT_EQ(g.kind, Kind::kMalformed);
  EXPECT_EQ(DescribeMalformed(g), DescribeMalformed(bad));
  Frame shortread;
  shortread.kind = Kind::kMalformed;
  shortread.received = 5;
  ASSERT_TRUE(ParseCandumpLine(CandumpLine(2, "can0", shortread), t, iface, g, why)) << why;
  EXPECT_EQ(DescribeMalformed(g), DescribeMalformed(shortread));
}

// Hostile text: each line is refused with its reason, never half-read.
TEST(CanCodec, CandumpParserRefusesHostileText) {
  struct Case {
    const char* line;
    const char* why;
  };
  for (const Case& c : {
           Case{"(inf) can0 0CFF1013#00", "is not a timestamp"},
           Case{"(nan) can0 0CFF1013#00", "is not a timestamp"},
           Case{"(1e9) can0 0CFF1013#00", "is not a timestamp"},
           Case{"(-1.000000) can0 0CFF1013#00", "is not a timestamp"},
           Case{"(0x10.5) can0 0CFF1013#00", "is not a timestamp"},
           Case{"(1234567890123.000000) can0 0CFF1013#00", "is not a timestamp"},
           Case{"(1.0000000000) can0 0CFF1013#00", "is not a timestamp"},
           Case{"(1.000000) can0", "expected an interface and a frame"},
           Case{"(1.000000)can0 0CFF1013#00", "expected ' ' after the timestamp"},
           Case{"(1.000000) can0 0CFF1013", "expected ID#DATA"},
           Case{"(1.000000) can0 10CFF1013#00", "is not an identifier"},
           Case{"(1.000000) can0 CFF1013#00", "is not an identifier"},
           Case{"(1.000000) can0 -0000001#00", "is not an identifier"},
           Case{"(1.000000) can0  0CFF1013#00", "unexpected text after the frame"},
           Case{"(1.000000) can0 0x1#00", "is not an identifier"},
           Case{"(1.000000) can0 800#00", "exceeds 7FF"},
           Case{"(1.000000) can0 FFFFFFFF#00", "exceeds 29 bits"},
           Case{"(1.000000) can0 4CFF1013#00", "exceeds 29 bits"},
           Case{"(1.000000) can0 0CFF1013#0", "data must be 0-8 bytes"},
           Case{"(1.000000) can0 0CFF1013#000000000000000000", "data must be 0-8 bytes"},
           Case{"(1.000000) can0 0CFF1013#ZZ", "is not hexadecimal data"},
           Case{"(1.000000) can0 0CFF1013#+1", "is not hexadecimal data"},
           Case{"(1.000000) can0 0CFF1013#R9", "expected R or R0-R8"},
           Case{"(1.000000) can0 0CFF1013#00 junk", "unexpected text after the frame"},
           Case{"(1.000000) can0 0CFF1013#00\r", "unexpected text after the frame"},
           Case{"# (1.000000) can0 0CFF1013#00", "not a malformed frame's"},
           Case{"# (1.000000) can0 malformed: who knows", "without its reason"},
           Case{"hello", "expected '('"},
       }) {
    double t = 0;
    std::string iface, why;
    Frame f;
    EXPECT_FALSE(ParseCandumpLine(c.line, t, iface, f, why)) << c.line;
    EXPECT_NE(why.find(c.why), std::string::npos) << c.line << ": " << why;
    EXPECT_LE(f.len, 8);
  }
  // Empty data is a frame of length 0; the largest identifiers are fine.
  double t = 0;
  std::string iface, why;
  Frame f;
  ASSERT_TRUE(ParseCandumpLine("(1.5) can0 1FFFFFFF#", t, iface, f, why)) << why;
  EXPECT_EQ(f.id, 0x1FFFFFFFu);
  EXPECT_EQ(f.len, 0);
  ASSERT_TRUE(ParseCandumpLine("(1.000000000) vcan0 7FF#0102", t, iface, f, why)) << why;
  EXPECT_FALSE(f.extended);
}

}  // namespace
}  // namespace crane::can

// Test vectors for the independent reader: "ID DATA name=value ...".
int main(int argc, char** argv) {
  if (argc > 1 && std::strcmp(argv[1], "--vectors") == 0) {
    using namespace crane::can;
    Encoder e;
    auto print = [](const Frame& f, const std::string& values) {
      std::printf("%08X ", f.id);
      for (int i = 0; i < f.len; ++i) std::printf("%02X", f.data[i]);
      std::printf(" %s\n", values.c_str());
    };
    for (double u : {-1.0, -0.37, 0.0, 0.5, 1.0}) {
      print(e.ValveCommand(0, u), "FlowCommand=" + std::to_string(u));
      print(e.ValveCommand(2, u), "FlowCommand=" + std::to_string(u));
    }
    print(e.Positions(0.395, 0.6151, 4.168), "XMain=0.395 XKnuckle=0.6151 XTelescope=4.168");
    print(e.Positions(0.0, 1.3107, 13.107), "XMain=0 XKnuckle=1.3107 XTelescope=13.107");
    print(e.PressuresMainKnuckle(133.3e5, 10e5, -1e5, 408.5e5), "PaMain=133.3 PbMain=10 PaKnuckle=-1 PbKnuckle=408.5");
    print(e.PressuresTelescope(245.67e5, -1e5), "PaTelescope=245.67 PbTelescope=-1");
    print(e.Heartbeat(Controller::kRunning, 12345), "State=1 Cycle=12345");
    print(e.Heartbeat(Controller::kStopping, 65535), "State=3 Cycle=65535");
    print(e.EcuStatus(Ecu::kFault, 42, 54321), "State=2 FaultCode=42 Cycle=54321");
    return 0;
  }
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
