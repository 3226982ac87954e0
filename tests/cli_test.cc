// End-to-end: the crane CLI's output, exit codes and messages (kinematics, model-check,
// experiment, calibrate, render, batch); crane replay's: tests/replay_cli_test.cc.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <initializer_list>
#include <cmath>
#include <cstdio>
#include <fmt/format.h>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>

#include "controller/kinematics/nominal.h"
#include "tests/cli_expect.h"

namespace {

using crane::tests::IsIoError;
using crane::tests::IsUsageError;
using crane::tests::Result;
using crane::tests::RunCrane;
using crane::tests::RunShell;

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
  const std::string tip =
      std::to_string(fwd["tip_x_m"].get<double>()) + "," + std::to_string(fwd["tip_z_m"].get<double>());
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
  EXPECT_TRUE(
      IsUsageError(RunCrane("experiment lab-path --weights /nonexistent/w.json --out " + out), "/nonexistent/w.json"));
  EXPECT_FALSE(std::ifstream(out + "/lab-path_summary.json").good()) << "no output after bad input";
  EXPECT_NE(std::system(("test -d " + out).c_str()), 0) << "not even the folder";
  const std::string bad = ::testing::TempDir() + "/bad_campaign.csv";
  std::ofstream(bad)
      << "point,payload_kg,x_m_m,x_k_m,x_t_m,tip_x_m,tip_z_m,p_a_main_pa,p_b_main_pa\n0,0,0.4,x,3,7,1,1,1\n";
  EXPECT_TRUE(IsUsageError(RunCrane("train " + bad + " --weights-out " + ::testing::TempDir() + "/w.json"),
                           bad + ":2: column 'x_k_m': 'x'"));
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
  EXPECT_TRUE(IsUsageError(RunCrane("calibrate --evaluate " + ::testing::TempDir() + "/cli_eval_bad --held-out 2"),
                           "--held-out"));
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
  for (const char* run : {"uncompensated", "compensated"}) {
    std::ifstream f(out + "/impulse_" + run + ".csv");
    std::string header;
    ASSERT_TRUE(std::getline(f, header)) << run;
    EXPECT_EQ(header.rfind("time_s,ref_main_m", 0), 0u) << header;
  }
}

TEST(Cli, RenderBadInputIsExitCode2) {
  EXPECT_TRUE(IsUsageError(RunCrane("render no-such-experiment")));
  EXPECT_TRUE(IsUsageError(RunCrane("render impulse --width 641 --out " + ::testing::TempDir() + "/render_bad"),
                           "--width 641"));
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

TEST(Cli, OutputTheSystemWillNotWriteIsExitCode1NamingPathAndReason) {
  EXPECT_TRUE(IsIoError(RunCrane("render impulse --video /proc/no/such/dir/clip.mp4"), "/proc/no/such/dir",
                        "No such file or directory"));
  EXPECT_TRUE(IsIoError(RunCrane("render impulse --out /proc/forbidden/out"), "/proc/forbidden/out",
                        "No such file or directory"));
  EXPECT_TRUE(IsIoError(
      RunCrane(std::string("batch ") + CRANE_SOURCE_DIR + "/sweeps/payload-and-gain.yaml --out /proc/forbidden/b"),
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
  std::ofstream(dir + "/s.yaml") << "base: " << CRANE_SOURCE_DIR
                                 << "/scenarios/lab-path/uncompensated.yaml\nproduct:\n  payload: [300, -1]\n";
  EXPECT_TRUE(
      IsUsageError(RunCrane("batch " + dir + "/s.yaml --out " + dir + "/out"), dir + "/s.yaml:3: payload: case-0001"));
  EXPECT_NE(std::system(("test -e " + dir + "/out").c_str()), 0) << "nothing written";
}

// crane replay on damaged logs. A good log: the crane ECU's four frames per

}  // namespace
