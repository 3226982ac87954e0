// End-to-end: the crane CLI's output, exit codes and messages.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <fstream>
#include <initializer_list>
#include <cmath>
#include <cstdio>
#include <fmt/format.h>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>
#include <sys/wait.h>

#include <deque>
#include <vector>

#include "backends/can/can_crane.h"
#include "tests/can_safety.h"
#include "tests/run_shell.h"
#include "controller/kinematics/nominal.h"

namespace {

using crane::tests::Result;
using crane::tests::RunShell;
Result RunCrane(const std::string& args) { return RunShell(std::string(CRANE_BIN) + " " + args + " 2>&1"); }

// Bad input: exit code 2 and a message naming each of `needles`.
::testing::AssertionResult IsUsageError(const Result& r, std::initializer_list<std::string> needles = {}) {
  if (r.code != 2) return ::testing::AssertionFailure() << "exit code " << r.code << ", not 2:\n" << r.out;
  for (const auto& n : needles)
    if (r.out.find(n) == std::string::npos)
      return ::testing::AssertionFailure() << "no '" << n << "' in:\n" << r.out;
  return ::testing::AssertionSuccess();
}
::testing::AssertionResult IsUsageError(const Result& r, const std::string& needle) { return IsUsageError(r, {needle}); }

TEST(Cli, KinematicsJsonMatchesTheLibrary) {
  const auto r = RunCrane("kinematics --xm 0.395 --xk 0.6151 --xt 4.168 --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  const auto& g = crane::controller::NominalGeometry();
  const auto tip = crane::kinematics::TipOf(g, {0.395, 0.6151, 4.168});
  EXPECT_DOUBLE_EQ(j["tip_x_m"].get<double>(), tip->x);
  EXPECT_DOUBLE_EQ(j["tip_z_m"].get<double>(), tip->z);
  EXPECT_NEAR(j["length_m"]["main"].get<double>(), 1.38, 1e-12);
  EXPECT_TRUE(j.contains("theta_m_rad") && j.contains("theta_k_rad"));
}

TEST(Cli, KinematicsInverseReturnsToTheTip) {
  const auto fwd = nlohmann::json::parse(RunCrane("kinematics --xm 0.45 --xk 0.6 --xt 3 --json").out);
  const std::string tip = std::to_string(fwd["tip_x_m"].get<double>()) + "," + std::to_string(fwd["tip_z_m"].get<double>());
  const auto r = RunCrane("kinematics --tip " + tip + " --xt 3 --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["x_m"].get<double>(), 0.45, 1e-5);  // to_string keeps 6 decimals of the tip
  EXPECT_NEAR(j["x_k"].get<double>(), 0.6, 1e-5);
}

TEST(Cli, BadInputIsExitCode2NamingTheValue) {
  EXPECT_TRUE(IsUsageError(RunCrane("kinematics --xm 1.38 --xk 0.6 --xt 3"), "x_m = 1.38"));
  EXPECT_TRUE(IsUsageError(RunCrane("kinematics --tip 40,1 --xt 3"), "--tip 40,1"));
  EXPECT_TRUE(IsUsageError(RunCrane("kinematics --tip 4,x --xt 3"), "'x' is not a number"));
  EXPECT_TRUE(IsUsageError(RunCrane("kinematics --xm abc --xk 0.6 --xt 3")));
  EXPECT_TRUE(IsUsageError(RunCrane("no-such-command")));
  EXPECT_TRUE(IsUsageError(RunCrane("model-check --model /nonexistent.xml"), "/nonexistent.xml"));
}

TEST(Cli, HelpExitsZero) {
  EXPECT_EQ(RunCrane("--help").code, 0);
  EXPECT_EQ(RunCrane("kinematics --help").code, 0);
  EXPECT_EQ(RunCrane("model-check --help").code, 0);
}

TEST(Cli, ModelCheckJsonIsComputedAndPasses) {
  const auto r = RunCrane("model-check --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["mujoco_version"], MUJOCO_VERSION);
  EXPECT_NEAR(j["equilibrium_deflection_mm"].get<double>(), 56.8, 0.05 * 56.8);
  EXPECT_FALSE(j.contains("static_deflection_mm")) << "the lockstep runs' metric, not model-check's";
  ASSERT_GE(j["natural_frequency"].size(), 5u);
  for (const auto& f : j["natural_frequency"]) {
    EXPECT_TRUE(f.contains("x_t") && f.contains("model_rad_s") && f.contains("paper_rad_s"));
  }
  EXPECT_LT(j["fk_max_error_mm"].get<double>(), 0.1);
  EXPECT_LT(j["actuator_inverse_max_error_mm"].get<double>(), 2.0);
  // The hydraulics' figures are there, per cylinder and direction.
  for (const char* c : {"main", "knuckle", "telescope"})
    for (const char* dir : {"out", "in"}) {
      const auto& e = j["feedforward_velocity"][c][dir];
      EXPECT_TRUE(e.contains("model_m_s") && e.contains("paper_m_s")) << c << " " << dir;
      EXPECT_LE(std::abs(e["error_pct"].get<double>()), 5.0) << c << " " << dir;
    }
  // The telescope's is its full stroke's mean; each pair of stages is beside it.
  for (const char* dir : {"out", "in"}) {
    const auto& e = j["feedforward_velocity"]["telescope"][dir];
    EXPECT_EQ(e["model_is"], "full stroke mean") << dir;
    EXPECT_TRUE(e.contains("stages_1_2_m_s") && e.contains("stages_3_4_m_s")) << dir;
  }
  EXPECT_EQ(j["telescope_sequence"]["out"]["order"][0], 1);
  EXPECT_EQ(j["telescope_sequence"]["out"]["order"].size(), 4u);
  EXPECT_TRUE(j["pass"].get<bool>());
}

TEST(Cli, BadPluginAttributeIsExitCode2NamingIt) {
  // A copy of the shipped model with one attribute broken, beside the structure it includes.
  const std::string dir = ::testing::TempDir() + "/cli_bad_attribute";
  const std::string mjcf = std::string(CRANE_MJCF_DIR);
  ASSERT_EQ(std::system(("mkdir -p " + dir + " && cp " + mjcf + "/crane_structure.xml " + dir + "/ && sed "
                         "'s#<config key=\"rod\" value=\"0.100\"/>#<config key=\"rod\" value=\"1e-1x\"/>#' " +
                         mjcf + "/crane.xml > " + dir + "/crane.xml")
                            .c_str()),
            0);
  EXPECT_TRUE(IsUsageError(RunCrane("model-check --model " + dir + "/crane.xml"),
                           {"attribute 'rod' = '1e-1x' is not a number", dir + "/crane.xml"}));
}

TEST(Cli, ExperimentBadInputIsExitCode2NamingTheValue) {
  EXPECT_TRUE(IsUsageError(RunCrane("experiment lab-path --from 1.38,0.6,3"), "x_m = 1.38"));
  EXPECT_TRUE(IsUsageError(RunCrane("experiment lab-path --to 0.4,0.6"), "--to '0.4,0.6'"));
  EXPECT_TRUE(IsUsageError(RunCrane("experiment lab-path --payload -5"), "--payload -5"));
  EXPECT_TRUE(IsUsageError(RunCrane("experiment no-such-experiment")));
  const std::string out = ::testing::TempDir() + "/cli_experiment_bad";
  ASSERT_EQ(std::system(("rm -rf " + out).c_str()), 0);
  EXPECT_TRUE(IsUsageError(RunCrane("experiment lab-path --weights /nonexistent/w.json --out " + out), "/nonexistent/w.json"));
  EXPECT_FALSE(std::ifstream(out + "/lab-path_summary.json").good()) << "no output after bad input";
  EXPECT_NE(std::system(("test -d " + out).c_str()), 0) << "not even the folder";
  const std::string bad = ::testing::TempDir() + "/bad_campaign.csv";
  std::ofstream(bad) << "point,payload_kg,x_m_m,x_k_m,x_t_m,tip_x_m,tip_z_m,p_a_main_pa,p_b_main_pa\n0,0,0.4,x,3,7,1,1,1\n";
  EXPECT_TRUE(IsUsageError(RunCrane("train " + bad + " --weights-out " + ::testing::TempDir() + "/w.json"), bad + ":2: column 'x_k_m': 'x'"));
}

TEST(Cli, CalibrateBadInputIsExitCode2NamingTheOption) {
  const std::string out = ::testing::TempDir() + "/cli_calibrate_bad.csv";
  std::remove(out.c_str());
  const std::string o = " --points 4 --out " + out;
  EXPECT_TRUE(IsUsageError(RunCrane("calibrate --tracker-noise=-1" + o), "--tracker-noise -1"));
  EXPECT_TRUE(IsUsageError(RunCrane("calibrate --tracker-noise-per-m 0.5" + o), "--tracker-noise-per-m 0.5"));
  EXPECT_TRUE(IsUsageError(RunCrane("calibrate --read=-2" + o), "--read -2"));
  EXPECT_TRUE(IsUsageError(RunCrane("calibrate --drive --drive-settle 1e9" + o), "--drive-settle"));
  EXPECT_TRUE(IsUsageError(RunCrane("calibrate --drive --load-ramp nan" + o), "--load-ramp"));
  EXPECT_TRUE(IsUsageError(RunCrane("calibrate --realistic --sensors /nonexistent/s.yaml" + o), "/nonexistent/s.yaml"));
  EXPECT_TRUE(IsUsageError(RunCrane("calibrate --seed abc" + o), "--seed"));
  EXPECT_TRUE(IsUsageError(RunCrane("calibrate --first 0" + o), "--first"));
  EXPECT_TRUE(IsUsageError(RunCrane("calibrate --evaluate " + ::testing::TempDir() + "/cli_eval_bad --held-out 2"), "--held-out"));
  EXPECT_FALSE(std::ifstream(out).good()) << "no campaign after bad input";
}

TEST(Cli, ImpulseExperimentWritesCsvsAndJson) {
  const std::string out = ::testing::TempDir() + "/cli_impulse";
  const auto r = RunCrane("experiment impulse --json --out " + out);
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_GT(j["damping_ratio"]["on"].get<double>(), j["damping_ratio"]["off"].get<double>());
  EXPECT_TRUE(j.contains("settling_time_s") && j.contains("realtime_factor") && j.contains("wall_s"));
  EXPECT_NEAR(j["simulated_s"].get<double>(), 50.0, 1e-6);  // two runs of 25 s
  // The deflection against time, drawn by gnuplot, written atomically.
  ASSERT_TRUE(j.contains("plots")) << r.out;
  EXPECT_EQ(j["plots"][0].get<std::string>(), out + "/impulse_deflection.png");
  std::ifstream png(out + "/impulse_deflection.png", std::ios::binary);
  std::string magic(4, '\0');
  png.read(magic.data(), 4);
  EXPECT_EQ(magic.substr(1, 3), "PNG");
  EXPECT_FALSE(std::ifstream(out + "/impulse_deflection.png.tmp").good());
  for (const char* run : {"dynamic-off", "dynamic-on"}) {
    std::ifstream f(out + "/impulse_" + run + ".csv");
    std::string header;
    ASSERT_TRUE(std::getline(f, header)) << run;
    EXPECT_EQ(header.rfind("time_s,ref_main_m", 0), 0u) << header;
  }
}

TEST(Cli, RenderBadInputIsExitCode2) {
  EXPECT_TRUE(IsUsageError(RunCrane("render no-such-experiment")));
  EXPECT_TRUE(IsUsageError(RunCrane("render impulse --width 641 --out " + ::testing::TempDir() + "/render_bad"), "--width 641"));
  EXPECT_TRUE(IsUsageError(RunCrane("render impulse --layout diagonal --out " + ::testing::TempDir() + "/render_bad"),
                           {"--layout diagonal", "ghost or side-by-side"}));
  // A container the extension does not name: refused before anything is written.
  const std::string ext = ::testing::TempDir() + "/render_ext";
  ASSERT_EQ(std::system(("rm -rf " + ext).c_str()), 0);
  EXPECT_TRUE(IsUsageError(RunCrane("render impulse --out " + ext + " --video " + ext + "/v/clip.avi"),
                           {"--video " + ext + "/v/clip.avi", ".mp4, .mkv or .mov"}));
  EXPECT_FALSE(std::ifstream(ext).good()) << "nothing written after bad input";
}

// --video in a folder that does not exist yet: created as --out's is; the container is the
// extension's (Matroska for .mkv).
TEST(Cli, RenderCreatesTheVideosFolderAndWritesTheContainerItsExtensionNames) {
  const std::string d = ::testing::TempDir() + "/render_video_dir";
  ASSERT_EQ(std::system(("rm -rf " + d).c_str()), 0);
  const std::string video = d + "/new/sub/clip.mkv";
  const auto r =
      RunCrane("render lab-path --duration 1 --fps 5 --no-plots --no-close-up --out " + d + "/out --video " + video);
  EXPECT_NE(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("wrote " + video), std::string::npos) << r.out;
  const Result probe = RunShell("ffprobe -v error -show_entries format=format_name -of default=noprint_wrappers=1 '" +
                                video + "' 2>&1");
  EXPECT_NE(probe.out.find("format_name=matroska"), std::string::npos) << probe.out;
  EXPECT_FALSE(std::ifstream(video + ".tmp.mkv").good());
}

// An I/O failure: exit code 1, a message naming the path and the system's reason.
::testing::AssertionResult IsIoError(const Result& r, const std::string& path, const std::string& reason) {
  if (r.code != 1) return ::testing::AssertionFailure() << "exit code " << r.code << ", not 1:\n" << r.out;
  for (const auto& n : {path, reason})
    if (r.out.find(n) == std::string::npos) return ::testing::AssertionFailure() << "no '" << n << "' in:\n" << r.out;
  return ::testing::AssertionSuccess();
}

TEST(Cli, OutputTheSystemWillNotWriteIsExitCode1NamingPathAndReason) {
  EXPECT_TRUE(IsIoError(RunCrane("render impulse --video /proc/no/such/dir/clip.mp4"), "/proc/no/such/dir",
                        "No such file or directory"));
  EXPECT_TRUE(IsIoError(RunCrane("render impulse --out /proc/forbidden/out"), "/proc/forbidden/out", "No such file or directory"));
  EXPECT_TRUE(IsIoError(RunCrane(std::string("batch ") + CRANE_SOURCE_DIR + "/sweeps/payload-and-gain.yaml --out /proc/forbidden/b"),
                        "/proc/forbidden/b", "No such file or directory"));
}

// A disk that fills up while a CSV is written (here a file-size limit, with
// SIGXFSZ ignored so that write() fails with EFBIG as on a full disk):
// exit code 1 naming the file and the reason, no partial output left.
TEST(Cli, DiskFullWhileWritingIsExitCode1AndLeavesNothing) {
  const std::string out = ::testing::TempDir() + "/cli_disk_full";
  ASSERT_EQ(std::system(("rm -rf " + out).c_str()), 0);
  const Result full = RunShell("bash -c \"trap '' XFSZ; ulimit -f 8; exec " + std::string(CRANE_BIN) +
                               " experiment lab-path --jobs 1 --out " + out + "\" 2>&1");
  EXPECT_TRUE(IsIoError(full, out + "/lab-path_", "File too large"));
  EXPECT_NE(full.out.find(".csv.tmp: cannot write"), std::string::npos) << full.out;
  // Neither a CSV, its temporary, nor a summary stays behind.
  EXPECT_NE(std::system(("ls " + out + " | grep -q .").c_str()), 0) << "files left in " << out;
}

TEST(Cli, BadSweepIsExitCode2AndWritesNothing) {
  const std::string dir = ::testing::TempDir() + "/cli_bad_sweep";
  ASSERT_EQ(std::system(("rm -rf " + dir + " && mkdir -p " + dir).c_str()), 0);
  std::ofstream(dir + "/s.yaml") << "base: " << CRANE_SOURCE_DIR << "/scenarios/lab-path/payload.yaml\nproduct:\n  payload: [300, -1]\n";
  EXPECT_TRUE(IsUsageError(RunCrane("batch " + dir + "/s.yaml --out " + dir + "/out"), dir + "/s.yaml:3: payload: case-0001"));
  EXPECT_NE(std::system(("test -e " + dir + "/out").c_str()), 0) << "nothing written";
}

// crane replay on damaged logs. A good log: the crane ECU's four frames per
// cycle at 100 Hz, one candump line each.
std::vector<std::string> CraneLog(int cycles, double t0 = 1700000000.0) {
  crane::can::Encoder e;
  std::vector<std::string> lines;
  for (int k = 0; k < cycles; ++k) {
    const double t = t0 + k * 0.01;
    for (const auto& f : {e.Positions(0.4, 0.6, 3.0), e.PressuresMainKnuckle(130e5, 10e5, 116e5, 10e5),
                          e.PressuresTelescope(20e5, 22e5), e.EcuStatus(crane::can::Ecu::kReady, 0, static_cast<uint16_t>(k))}) {
      lines.push_back(crane::can::CandumpLine(t, "can0", f));
    }
  }
  return lines;
}

std::string WriteLog(const std::string& name, const std::vector<std::string>& lines, const std::string& eol = "\n") {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream f(path, std::ios::binary);
  for (const auto& l : lines) f << l << eol;
  return path;
}

std::string ReadAll(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

// Bad input: exit code 2 naming FILE:LINE and why, and no CSV written.
void ExpectBadLog(const std::string& log, const std::string& where, const std::string& why) {
  const std::string out = log + ".csv";
  std::remove(out.c_str());
  EXPECT_TRUE(IsUsageError(RunCrane("replay " + log + " --csv " + out), {where, why})) << log;
  EXPECT_FALSE(std::ifstream(out).good()) << "no output after bad input: " << out;
  EXPECT_FALSE(std::ifstream(out + ".tmp").good()) << "no partial output: " << out;
}

TEST(Cli, ReplayRejectsDamagedLogsNamingFileAndLine) {
  const auto good = CraneLog(50);  // 200 lines
  const int last = static_cast<int>(good.size());
  auto with = [&](int line, const std::string& text) {  // line 1-based
    auto l = good;
    l[line - 1] = text;
    return l;
  };
  auto at = [](const std::string& log, int line) { return log + ":" + std::to_string(line) + ":"; };
  std::string log;
  log = WriteLog("inf.log", with(last, "(inf) can0 0CFF1313#0100000000000000"));
  ExpectBadLog(log, at(log, last), "'inf' is not a timestamp");
  log = WriteLog("nan.log", with(3, "(nan) can0 0CFF1213#0100000000000000"));
  ExpectBadLog(log, at(log, 3), "'nan' is not a timestamp");
  log = WriteLog("future.log", with(last, "(1700086400.000000) can0 0CFF1313#0100000000000000"));
  ExpectBadLog(log, at(log, last), "the timestamp jumps");
  auto swapped = good;
  std::swap(swapped[3], swapped[4]);  // cycle 1's first frame before cycle 0's last
  log = WriteLog("backwards.log", swapped);
  ExpectBadLog(log, at(log, 5), "the timestamp goes backwards");
  auto reversed = good;
  std::reverse(reversed.begin(), reversed.end());
  log = WriteLog("reversed.log", reversed);
  ExpectBadLog(log, at(log, 5), "the timestamp goes backwards");
  // Cut by a crash: the last line without its end is not refused; the log replays up to it (exit 3).
  log = ::testing::TempDir() + "/truncated.log";
  {
    std::ofstream f(log, std::ios::binary);
    for (int i = 0; i + 1 < last; ++i) f << good[i] << "\n";
    f << good[last - 1].substr(0, 30);
  }
  const auto cut = RunCrane("replay " + log + " --csv " + log + ".csv");
  EXPECT_EQ(cut.code, 3) << cut.out;
  EXPECT_NE(cut.out.find("the log is cut: " + at(log, last) + " the last line has no end of line"), std::string::npos) << cut.out;
  // --out onto its own input, or onto the input through the CSV's temporary (a crashed run's NAME.tmp): refused.
  EXPECT_TRUE(IsUsageError(RunCrane("replay " + log + " --csv " + log), {"--csv " + log + " would overwrite the log"}));
  const std::string crashed = WriteLog("crashed.log.tmp", good);
  EXPECT_TRUE(IsUsageError(RunCrane("replay " + crashed + " --csv " + ::testing::TempDir() + "/crashed.log"),
                           {"would overwrite the log " + crashed}));
  EXPECT_EQ(ReadAll(crashed).size(), ReadAll(WriteLog("crashed.copy", good)).size()) << "the log was touched";
  log = WriteLog("id30.log", with(2, "(1700000000.000000) can0 4CFF1113#0000000000000000"));
  ExpectBadLog(log, at(log, 2), "exceeds 29 bits");
  log = WriteLog("id9.log", with(2, "(1700000000.000000) can0 00CFF1113#0000000000000000"));
  ExpectBadLog(log, at(log, 2), "is not an identifier");
  log = WriteLog("hex.log", with(2, "(1700000000.000000) can0 0CFF1113#00000000000000XY"));
  ExpectBadLog(log, at(log, 2), "is not hexadecimal data");
  log = WriteLog("len9.log", with(2, "(1700000000.000000) can0 0CFF1113#000000000000000000"));
  ExpectBadLog(log, at(log, 2), "data must be 0-8 bytes");
  log = WriteLog("odd.log", with(2, "(1700000000.000000) can0 0CFF1113#000"));
  ExpectBadLog(log, at(log, 2), "data must be 0-8 bytes");
  log = WriteLog("long.log", with(7, std::string(4000, 'A')));
  ExpectBadLog(log, at(log, 7), "line longer than 512 characters");
  std::vector<std::string> hours;  // one frame every 4.9 s: each step allowed, the whole too long
  for (int i = 0; i < 800; ++i) hours.push_back(fmt::format("({:.6f}) can0 0CFF1313#0100000000000000", 1700000000.0 + 4.9 * i));
  log = WriteLog("hours.log", hours);
  ExpectBadLog(log, at(log, 736), "the log is longer than 3600 s");
  log = WriteLog("empty.log", {});
  ExpectBadLog(log, log, "no crane frames in the log");
  const std::string dir = ::testing::TempDir() + "/replay_dir.log";
  ASSERT_EQ(std::system(("mkdir -p " + dir).c_str()), 0);
  ExpectBadLog(dir, dir, "is a directory, not a candump log");
  ExpectBadLog(::testing::TempDir() + "/no/such.log", "/no/such.log", "cannot open the log");
}

TEST(Cli, ReplayReadsCrlfExactlyLikeLfAndExitsOneOnAFault) {
  const auto good = CraneLog(50);
  const std::string lf = WriteLog("lf.log", good), crlf = WriteLog("crlf.log", good, "\r\n");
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
  const std::string log = WriteLog("gap.log", gap);
  const auto r = RunCrane("replay " + log + " --csv " + log + ".csv");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("FAULT t = 0.23 s: no sensor frame for more than 3 cycles"), std::string::npos) << r.out;
  EXPECT_TRUE(std::ifstream(log + ".csv").good()) << "a run that faults still writes its CSV";
}

// A deployment's log with rejected and foreign frames in it (written by
// CanCrane, as crane deploy --candump writes it) replays cleanly: every line
// reads, and the replay faults where the deployment did, with the same message.
TEST(Cli, ReplayOfALogWithRejectedFramesWrittenByCanCrane) {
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
    const std::string log = ::testing::TempDir() + "/deployed" + std::to_string(which) + ".log";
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
        for (const auto& f : {ecu.Positions(0.4, 0.6, 3.0), ecu.PressuresMainKnuckle(130e5, 10e5, 116e5, 10e5),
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
