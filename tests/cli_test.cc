// End-to-end: the crane CLI's output, exit codes and messages.
#include <gtest/gtest.h>

#include <array>
#include <cstdlib>
#include <fstream>
#include <initializer_list>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <sys/wait.h>

#include "controller/kinematics/kinematics.h"

namespace {

struct Result {
  int code;
  std::string out;  // stdout and stderr
};

Result RunCrane(const std::string& args) {
  const std::string cmd = std::string(CRANE_BIN) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return {-1, "popen failed: " + cmd};
  std::string out;
  std::array<char, 4096> buf;
  while (fgets(buf.data(), buf.size(), p)) out += buf.data();
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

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
  const auto& g = crane::kinematics::DefaultGeometry();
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
  EXPECT_NEAR(j["static_deflection_mm"].get<double>(), 56.8, 0.05 * 56.8);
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
  EXPECT_TRUE(IsUsageError(RunCrane("train " + bad + " --out " + ::testing::TempDir() + "/w.json"), bad + ":2: column 'x_k_m': 'x'"));
}

TEST(Cli, ImpulseExperimentWritesCsvsAndJson) {
  const std::string out = ::testing::TempDir() + "/cli_impulse";
  const auto r = RunCrane("experiment impulse --json --out " + out);
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_GT(j["damping_ratio"]["on"].get<double>(), j["damping_ratio"]["off"].get<double>());
  EXPECT_TRUE(j.contains("settling_time_s") && j.contains("realtime_factor") && j.contains("wall_s"));
  EXPECT_NEAR(j["simulated_s"].get<double>(), 40.0, 1e-6);
  for (const char* run : {"dynamic-off", "dynamic-on"}) {
    std::ifstream f(out + "/impulse_" + run + ".csv");
    std::string header;
    ASSERT_TRUE(std::getline(f, header)) << run;
    EXPECT_EQ(header.rfind("time_s,ref_main_m", 0), 0u) << header;
  }
}

TEST(Cli, RenderBadInputIsExitCode2) {
  EXPECT_TRUE(IsUsageError(RunCrane("render no-such-experiment")));
  EXPECT_TRUE(IsUsageError(RunCrane("render impulse --video /proc/no/such/dir/clip.mp4"), "/proc/no/such/dir/clip.mp4"));
  EXPECT_TRUE(IsUsageError(RunCrane("render impulse --out /proc/forbidden/out"), "/proc/forbidden/out"));
  EXPECT_TRUE(IsUsageError(RunCrane("render impulse --width 641 --out " + ::testing::TempDir() + "/render_bad"), "--width 641"));
}

TEST(Cli, BadSweepIsExitCode2AndWritesNothing) {
  const std::string dir = ::testing::TempDir() + "/cli_bad_sweep";
  ASSERT_EQ(std::system(("rm -rf " + dir + " && mkdir -p " + dir).c_str()), 0);
  std::ofstream(dir + "/s.yaml") << "base: " << CRANE_SOURCE_DIR << "/scenarios/lab-path/payload.yaml\nproduct:\n  payload: [300, -1]\n";
  EXPECT_TRUE(IsUsageError(RunCrane("batch " + dir + "/s.yaml --out " + dir + "/out"), dir + "/s.yaml:3: payload: case-0001"));
  EXPECT_NE(std::system(("test -e " + dir + "/out").c_str()), 0) << "nothing written";
}

}  // namespace
