// End-to-end: `crane run FILE.yaml` runs a scenario with its reference runs and reports the
// metrics a batch row has (the same numbers as `crane batch` of a one-case sweep of it), with the
// named experiments' files and exit codes; bad input is exit code 2 naming file, line and key.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <sys/wait.h>

#include "tests/test_files.h"

namespace {

using crane::test::Dir;
using crane::test::ReadAll;
using crane::test::Write;

struct Result {
  int code;
  std::string out;  // stdout only: --json is parsed from it
};

Result RunCrane(const std::string& args, const std::string& stderr_to = "2>/dev/null") {
  FILE* p = popen((std::string(CRANE_BIN) + " " + args + " " + stderr_to).c_str(), "r");
  if (!p) return {-1, "popen failed"};
  std::string out;
  std::array<char, 4096> buf;
  while (fgets(buf.data(), buf.size(), p)) out += buf.data();
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}
Result RunCraneBoth(const std::string& args) {  // stdout and stderr
  return RunCrane(args, "2>&1");
}

// A short compensated run with an impulse: every kind of metric (static, motion, decay); the
// dynamic compensator alone needs no estimator weights.
const char* kScenario =
    "name: short\n"
    "payload: 581\n"
    "duration: 30\n"
    "path:\n"
    "  from: [0.395, 0.6151, 3.288]\n"
    "  to: [0.42, 0.6151, 3.0]\n"
    "  start: 0.5\n"
    "  duration: 5\n"
    "impulses:\n"
    "  - {time: 9, duration: 0.1, force: 4000}\n"
    "controller:\n"
    "  dynamic_compensation: true\n";

TEST(Run, ScenarioFileReportsTheBatchRowsMetricsAndWritesTheExperimentsFiles) {
  const std::string d = Dir("run_scenario");
  const std::string file = Write(d, "short.yaml", kScenario);
  const auto r = RunCrane("run " + file + " --json --out " + d + "/out");
  ASSERT_TRUE(r.code == 0 || r.code == 1) << r.out;
  const auto j = nlohmann::ordered_json::parse(r.out);
  EXPECT_EQ(j["scenario"], file);
  // The references first (the named experiments' order), then the scenario's run.
  ASSERT_EQ(j["runs"].size(), 3u) << r.out;
  EXPECT_EQ(j["runs"][0]["name"], "unloaded");
  EXPECT_EQ(j["runs"][0]["payload_kg"], 0.0);
  EXPECT_EQ(j["runs"][1]["name"], "uncompensated");
  EXPECT_EQ(j["runs"][1]["dynamic_compensation"], false);
  EXPECT_EQ(j["runs"][2]["name"], "compensated");  // each run named for what it is, as the palette shows it
  EXPECT_EQ(r.code, j["runs"][2]["ok"].get<bool>() ? 0 : 1) << "the exit code is the scenario's run's verdict";
  for (const auto& run : j["runs"]) {
    EXPECT_EQ(run["csv"], d + "/out/short_" + run["name"].get<std::string>() + ".csv");
    EXPECT_TRUE(std::filesystem::exists(run["csv"].get<std::string>())) << run;
  }
  EXPECT_TRUE(std::filesystem::exists(d + "/out/short_summary.json"));
  EXPECT_EQ(nlohmann::ordered_json::parse(ReadAll(d + "/out/short_summary.json"))["metrics"], j["metrics"]);

  // The same scenario as a one-case sweep: the batch row has the same metrics, to the last digit.
  const std::string sweep = Write(d, "one.yaml", "base: short.yaml\n");
  const auto b = RunCrane("batch " + sweep + " --jobs 2 --out " + d + "/batch");
  ASSERT_TRUE(b.code == 0 || b.code == 1) << b.out;
  const auto row = nlohmann::ordered_json::parse(ReadAll(d + "/batch/case-0000/summary.json"));
  const auto& m = j["metrics"];
  int numbers = 0;
  for (const auto& [key, value] : m.items()) {
    if (key == "simulated_s" || key == "ok" || key == "verdict" || key == "verdict_reason" || key == "failure" ||
        value.is_number()) {
      EXPECT_EQ(value, row[key]) << key;
      numbers += value.is_number();
    }
  }
  EXPECT_GE(numbers, 8) << m.dump(2);
  for (const char* key : {"static_deflection_mm", "reduction_pct", "motion_max_z_mm", "damping_ratio", "damping_gain"})
    EXPECT_TRUE(m.contains(key)) << key;
  for (const auto& [key, why] : row["null_reasons"].items()) EXPECT_EQ(j["null_reasons"][key], why) << key;
}

TEST(Run, UncompensatedScenarioHasOneReferenceAndNoReduction) {
  const std::string d = Dir("run_uncompensated");
  std::string text = kScenario;
  text.replace(text.find("  dynamic_compensation: true"), 28, "  dynamic_compensation: false");
  text.erase(text.find("impulses:"), text.find("controller:") - text.find("impulses:"));  // to rest and settle
  const auto r = RunCrane("run " + Write(d, "plain.yaml", text) + " --json --out " + d + "/out");
  ASSERT_TRUE(r.code == 0 || r.code == 1) << r.out;
  const auto j = nlohmann::ordered_json::parse(r.out);
  ASSERT_EQ(j["runs"].size(), 2u);
  EXPECT_EQ(j["runs"][0]["name"], "unloaded");
  EXPECT_TRUE(j["metrics"]["reduction_pct"].is_null());
  EXPECT_TRUE(j["metrics"]["static_deflection_mm"].is_number()) << j["null_reasons"];
  EXPECT_TRUE(j["metrics"]["motion_max_z_mm"].is_number()) << j["null_reasons"];
  EXPECT_EQ(r.code, 0) << "settled: " << j["runs"][1]["verdict_reason"];
}

TEST(Run, TableNamesTheScenarioAndItsMetrics) {
  const std::string d = Dir("run_table");
  const auto r = RunCraneBoth("run " + Write(d, "short.yaml", kScenario) + " --out " + d + "/out");
  ASSERT_TRUE(r.code == 0 || r.code == 1) << r.out;
  EXPECT_NE(r.out.find("scenario " + d + "/short.yaml"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("static_deflection_mm"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("wrote " + d + "/out/short_summary.json"), std::string::npos) << r.out;
}

TEST(Run, BadScenarioIsExitCode2NamingFileLineAndKeyAndWritesNothing) {
  const std::string d = Dir("run_bad");
  std::string text = kScenario;
  text.replace(text.find("payload: 581"), 12, "payload: -3");
  const std::string file = Write(d, "bad.yaml", text);
  const auto r = RunCraneBoth("run " + file + " --out " + d + "/out");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find(file + ":2: payload: -3 is outside"), std::string::npos) << r.out;
  EXPECT_FALSE(std::filesystem::exists(d + "/out"));
  const auto none = RunCraneBoth("run " + d + "/none.yaml --out " + d + "/out");
  EXPECT_EQ(none.code, 2) << none.out;
  EXPECT_NE(none.out.find(d + "/none.yaml: cannot open the scenario file"), std::string::npos) << none.out;
  EXPECT_FALSE(std::filesystem::exists(d + "/out"));
}

}  // namespace
