// End-to-end: crane replay on candump logs, damaged (exit code 2 naming file and line, no
// output), with CRLF line ends, and as CanCrane writes them with rejected frames in them.
#include <gtest/gtest.h>

#include <cstdio>
#include <deque>
#include <fmt/format.h>
#include <fstream>
#include <string>
#include <vector>

#include "backends/can/can_crane.h"
#include "tests/can_safety.h"
#include "tests/cli_expect.h"
#include "tests/test_files.h"

namespace {

using crane::tests::IsUsageError;
using crane::tests::Result;
using crane::tests::RunCrane;

std::vector<std::string> CraneLog(int cycles, double t0 = 1700000000.0) {
  crane::can::Encoder e;
  std::vector<std::string> lines;
  for (int k = 0; k < cycles; ++k) {
    const double t = t0 + k * 0.01;
    for (const auto& f :
         {e.Positions(0.4, 0.6, 3.0), e.PressuresMainKnuckle(130e5, 10e5, 116e5, 10e5),
          e.PressuresTelescope(20e5, 22e5), e.EcuStatus(crane::can::Ecu::kReady, 0, static_cast<uint16_t>(k))}) {
      lines.push_back(crane::can::CandumpLine(t, "can0", f));
    }
  }
  return lines;
}

std::string WriteLog(const std::string& dir, const std::string& name, const std::vector<std::string>& lines,
                     const std::string& eol = "\n") {
  const std::string path = dir + "/" + name;
  std::ofstream f(path, std::ios::binary);
  for (const auto& l : lines) f << l << eol;
  return path;
}

using crane::test::ReadAll;

// Bad input: exit code 2 naming FILE:LINE and why, and no CSV written.
void ExpectBadLog(const std::string& log, const std::string& where, const std::string& why) {
  const std::string out = log + ".csv";
  std::remove(out.c_str());
  EXPECT_TRUE(IsUsageError(RunCrane("replay " + log + " --csv " + out), {where, why})) << log;
  EXPECT_FALSE(std::ifstream(out).good()) << "no output after bad input: " << out;
  EXPECT_FALSE(std::ifstream(out + ".tmp").good()) << "no partial output: " << out;
}

TEST(Cli, ReplayRejectsDamagedLogsNamingFileAndLine) {
  const std::string dir = crane::test::Dir("replay");
  const auto good = CraneLog(50);  // 200 lines
  const int last = static_cast<int>(good.size());
  auto with = [&](int line, const std::string& text) {  // line 1-based
    auto l = good;
    l[line - 1] = text;
    return l;
  };
  auto at = [](const std::string& log, int line) { return log + ":" + std::to_string(line) + ":"; };
  std::string log;
  log = WriteLog(dir, "inf.log", with(last, "(inf) can0 0CFF1313#0100000000000000"));
  ExpectBadLog(log, at(log, last), "'inf' is not a timestamp");
  log = WriteLog(dir, "nan.log", with(3, "(nan) can0 0CFF1213#0100000000000000"));
  ExpectBadLog(log, at(log, 3), "'nan' is not a timestamp");
  log = WriteLog(dir, "future.log", with(last, "(1700086400.000000) can0 0CFF1313#0100000000000000"));
  ExpectBadLog(log, at(log, last), "the timestamp jumps");
  auto swapped = good;
  std::swap(swapped[3], swapped[4]);  // cycle 1's first frame before cycle 0's last
  log = WriteLog(dir, "backwards.log", swapped);
  ExpectBadLog(log, at(log, 5), "the timestamp goes backwards");
  auto reversed = good;
  std::reverse(reversed.begin(), reversed.end());
  log = WriteLog(dir, "reversed.log", reversed);
  ExpectBadLog(log, at(log, 5), "the timestamp goes backwards");
  // Cut by a crash: the last line without its end is not refused; the log replays up to it (exit 3).
  log = dir + "/truncated.log";
  {
    std::ofstream f(log, std::ios::binary);
    for (int i = 0; i + 1 < last; ++i) f << good[i] << "\n";
    f << good[last - 1].substr(0, 30);
  }
  const auto cut = RunCrane("replay " + log + " --csv " + log + ".csv");
  EXPECT_EQ(cut.code, 3) << cut.out;
  EXPECT_NE(cut.out.find("the log is cut: " + at(log, last) + " the last line has no end of line"), std::string::npos)
      << cut.out;
  // --out onto its own input, or onto the input through the CSV's temporary (a crashed run's NAME.tmp): refused.
  EXPECT_TRUE(IsUsageError(RunCrane("replay " + log + " --csv " + log), {"--csv " + log + " would overwrite the log"}));
  const std::string crashed = WriteLog(dir, "crashed.log.tmp", good);
  EXPECT_TRUE(IsUsageError(RunCrane("replay " + crashed + " --csv " + dir + "/crashed.log"),
                           {"would overwrite the log " + crashed}));
  EXPECT_EQ(ReadAll(crashed).size(), ReadAll(WriteLog(dir, "crashed.copy", good)).size()) << "the log was touched";
  log = WriteLog(dir, "id30.log", with(2, "(1700000000.000000) can0 4CFF1113#0000000000000000"));
  ExpectBadLog(log, at(log, 2), "exceeds 29 bits");
  log = WriteLog(dir, "id9.log", with(2, "(1700000000.000000) can0 00CFF1113#0000000000000000"));
  ExpectBadLog(log, at(log, 2), "is not an identifier");
  log = WriteLog(dir, "hex.log", with(2, "(1700000000.000000) can0 0CFF1113#00000000000000XY"));
  ExpectBadLog(log, at(log, 2), "is not hexadecimal data");
  log = WriteLog(dir, "len9.log", with(2, "(1700000000.000000) can0 0CFF1113#000000000000000000"));
  ExpectBadLog(log, at(log, 2), "data must be 0-8 bytes");
  log = WriteLog(dir, "odd.log", with(2, "(1700000000.000000) can0 0CFF1113#000"));
  ExpectBadLog(log, at(log, 2), "data must be 0-8 bytes");
  log = WriteLog(dir, "long.log", with(7, std::string(4000, 'A')));
  ExpectBadLog(log, at(log, 7), "line longer than 512 characters");
  std::vector<std::string> hours;  // one frame every 4.9 s: each step allowed, the whole too long
  for (int i = 0; i < 800; ++i)
    hours.push_back(fmt::format("({:.6f}) can0 0CFF1313#0100000000000000", 1700000000.0 + 4.9 * i));
  log = WriteLog(dir, "hours.log", hours);
  ExpectBadLog(log, at(log, 736), "the log is longer than 3600 s");
  log = WriteLog(dir, "empty.log", {});
  ExpectBadLog(log, log, "no crane frames in the log");
  const std::string folder = dir + "/replay_dir.log";
  ASSERT_EQ(std::system(("mkdir -p " + folder).c_str()), 0);
  ExpectBadLog(folder, folder, "is a directory, not a candump log");
  ExpectBadLog(dir + "/no/such.log", "/no/such.log", "cannot open the log");
}

TEST(Cli, ReplayReadsCrlfExactlyLikeLfAndExitsOneOnAFault) {
  const std::string dir = crane::test::Dir("replay");
  const auto good = CraneLog(50);
  const std::string lf = WriteLog(dir, "lf.log", good), crlf = WriteLog(dir, "crlf.log", good, "\r\n");
  const auto a = RunCrane("replay " + lf + " --csv " + lf + ".csv");
  ASSERT_EQ(a.code, 0) << a.out;
  EXPECT_NE(a.out.find("no fault"), std::string::npos) << a.out;
  const auto b = RunCrane("replay " + crlf + " --csv " + crlf + ".csv");
  ASSERT_EQ(b.code, 0) << b.out;
  EXPECT_EQ(ReadAll(lf + ".csv"), ReadAll(crlf + ".csv"));
  EXPECT_GT(ReadAll(lf + ".csv").size(), 1000u);
  // The crane falls silent for 50 ms (allowed as a gap in the log): the replayed controller faults, exit 1,
  // in the cycle it would have live (last frames at 0.19 s; more than 3 cycles missed at 0.23 s).
  auto gap = good;
  gap.erase(gap.begin() + 4 * 20, gap.begin() + 4 * 25);
  const std::string log = WriteLog(dir, "gap.log", gap);
  const auto r = RunCrane("replay " + log + " --csv " + log + ".csv");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("FAULT t = 0.23 s: no sensor frame for more than 3 cycles"), std::string::npos) << r.out;
  EXPECT_TRUE(std::ifstream(log + ".csv").good()) << "a run that faults still writes its CSV";
}

// A deployment's log with rejected and foreign frames in it (written by
// CanCrane, as crane deploy --candump writes it) replays cleanly: every line
// reads, and the replay faults where the deployment did, with the same message.
TEST(Cli, ReplayOfALogWithRejectedFramesWrittenByCanCrane) {
  const std::string dir = crane::test::Dir("replay");
  using namespace crane::can;
  struct Queue : Transport {
    std::deque<Frame> q;
    std::string n = "can0";
    void Send(const Frame&) override {}
    bool Receive(Frame& f, double) override {
      if (q.empty()) return false;
      f = q.front();
      q.pop_front();
      return true;
    }
    const std::string& name() const override { return n; }
  };
  auto incident = [](int which) {
    Encoder other;
    Frame f = other.Positions(0.5, 0.6, 3.0);
    if (which == 0) f.data[1] ^= 0x40;  // corrupted: checksum
    if (which == 1) f = Frame{.id = kErrBusOff, .len = 8, .data = {}, .kind = Kind::kError};
    if (which == 2) f.kind = Kind::kMalformed, f.dlc = 15;
    return f;
  };
  for (int which = 0; which < 3; ++which) {
    const std::string log = dir + "/deployed" + std::to_string(which) + ".log";
    std::string fault;
    {
      std::FILE* file = std::fopen(log.c_str(), "w");
      ASSERT_TRUE(file);
      Queue bus;
      CanCrane crane(bus, 0.01, crane::test::DefaultCanSafety(), file);
      crane.Configure(0.0);
      crane.Activate(0.0);
      Encoder ecu;
      for (int k = 0; k < 40; ++k) {
        for (const auto& f :
             {ecu.Positions(0.4, 0.6, 3.0), ecu.PressuresMainKnuckle(130e5, 10e5, 116e5, 10e5),
              ecu.PressuresTelescope(20e5, 22e5), ecu.EcuStatus(Ecu::kReady, 0, static_cast<uint16_t>(k))}) {
          bus.q.push_back(f);
        }
        if (k == 12) {  // foreign traffic (no fault), then the incident
          Frame rtr{.id = kPositions, .len = 8, .data = {}, .kind = Kind::kRemote};
          Frame sff{.id = 0x123, .len = 2, .data = {1, 2}, .kind = Kind::kData, .extended = false};
          Frame arbitration{.id = kErrLostArbitration, .len = 8, .data = {}, .kind = Kind::kError};
          bus.q.insert(bus.q.end(), {rtr, sff, arbitration, incident(which)});
        }
        crane::controller::CraneState st;
        crane.Read(k * 0.01, 0.01, st);
        crane::controller::ValveCommand c;
        c.u = {0.1, 0.1, 0.1};
        crane.Write(k * 0.01, 0.01, c);
      }
      fault = crane.fault();
      std::fclose(file);
    }
    ASSERT_NE(fault, "") << which;
    const auto r = RunCrane("replay " + log + " --csv " + log + ".csv");
    EXPECT_EQ(r.code, 1) << r.out;
    EXPECT_NE(r.out.find("FAULT " + fault + " (found by the replay)\n"), std::string::npos)
        << "deployed: " << fault << "\nreplayed: " << r.out;
  }
}

}  // namespace
