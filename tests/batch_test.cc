// Batches: the same outputs for any number of jobs and shards, the
// experiments' metrics, interruption and resume of a real batch process,
// merges, plots over the keys, runs that fail.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <thread>

#include "scenario/scenario.h"
#include "studies/batch.h"
#include "studies/experiments.h"
#include "studies/statistics.h"
#include "tests/scenario_test_data.h"
#include "tests/test_files.h"

namespace crane::sim {
using namespace crane::studies;  // the runs and measurements on the plant
namespace fs = std::filesystem;
using test::Dir;
using test::kGood;
using test::ReadAll;
using test::Write;
namespace {

std::string SmallSweep(const std::string& d, int cases) {
  Write(d, "base.yaml", kGood);
  std::string payloads;
  for (int i = 0; i < cases; ++i) payloads += (i ? ", " : "") + std::to_string(300 + 25 * i);
  return Write(d, "s.yaml", "base: base.yaml\nproduct:\n  payload: [" + payloads + "]\n");
}

TEST(Batch, SameOutputsForOneAndTwoJobs) {
  const std::string d = Dir("batch_jobs");
  const auto sweep = LoadSweep(SmallSweep(d, 4));
  BatchOptions a{d + "/one", 1, {}, {}}, b{d + "/two", 2, {}, {}};
  const auto ra = RunBatch(sweep, a), rb = RunBatch(sweep, b);
  EXPECT_EQ(ra.failed, 0);
  EXPECT_EQ(ra.plants, 1);
  EXPECT_EQ(ra.models_compiled, 1) << "four payloads, one plant";
  EXPECT_EQ(rb.models_compiled, 1);
  for (const auto& c : sweep.cases) {
    const std::string x = ReadAll(a.out_dir + "/" + c.id + "/run.csv"),
                      y = ReadAll(b.out_dir + "/" + c.id + "/run.csv");
    EXPECT_GT(x.size(), 10000u);
    EXPECT_TRUE(x == y) << c.id;
  }
  EXPECT_EQ(ReadAll(a.out_dir + "/summary.csv"), ReadAll(b.out_dir + "/summary.csv"));
}

// One set of metrics: a batch case's static deflection and reduction are the
// paper's (against the same plant and path unloaded, and uncompensated), as
// the experiment reports them.
TEST(Batch, MetricsAreTheExperimentsForTheStockCompensatedLabPath) {
  const std::string d = Dir("batch_metrics");
  const auto sweep = LoadSweep(Write(d, "s.yaml", "base: " + ScenarioDir() + "/lab-path/compensated.yaml\n"));
  const auto r = RunBatch(sweep, BatchOptions{d + "/out", 2, {}, {}});
  ASSERT_EQ(r.failed, 0);
  const auto row = nlohmann::json::parse(ReadAll(d + "/out/case-0000/summary.json"));
  ExperimentOptions o;
  o.name = "lab-path";
  const auto e = RunExperiment(o).summary;
  const double batch_mm = row["static_deflection_mm"], exp_mm = e["static_deflection_mm"]["compensated"];
  EXPECT_NEAR(batch_mm, exp_mm, 0.05);
  EXPECT_NEAR(row["reduction_pct"].get<double>(), e["reduction_pct"].get<double>(), 0.1);
  std::printf("[ figures  ] batch %.4f mm, %.3f%%; experiment %.4f mm, %.3f%%\n", batch_mm,
              row["reduction_pct"].get<double>(), exp_mm, e["reduction_pct"].get<double>());
}

TEST(Batch, KilledBatchResumesAndLosesNothing) {
  const std::string d = Dir("batch_kill");
  const std::string sweep = SmallSweep(d, 10);
  // The uninterrupted reference.
  BatchOptions ref{d + "/ref", 2, {}, {}};
  RunBatch(LoadSweep(sweep), ref);
  // A real batch process, SIGKILLed once a few cases are complete.
  const std::string out = d + "/killed";
  const pid_t pid = fork();
  if (pid == 0) {
    execl(CRANE_BIN, CRANE_BIN, "batch", sweep.c_str(), "--out", out.c_str(), "--jobs", "1",
          static_cast<char*>(nullptr));
    _exit(127);
  }
  ASSERT_GT(pid, 0);
  auto complete = [&] {
    int n = 0;
    for (int i = 0; i < 10; ++i) n += fs::exists(fmt::format("{}/case-{:04d}/summary.json", out, i));
    return n;
  };
  const auto start = std::chrono::steady_clock::now();
  while (complete() < 3 && std::chrono::steady_clock::now() - start < std::chrono::seconds(60))
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  const int before = complete();
  ASSERT_GE(before, 3);
  ASSERT_LT(before, 10) << "the batch finished before it could be killed";
  // Started again with the same command: what was complete is skipped.
  const std::string cmd = std::string(CRANE_BIN) + " batch " + sweep + " --out " + out + " --jobs 1 2>/dev/null";
  FILE* p = popen(cmd.c_str(), "r");
  std::string text;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p)) text += buf;
  EXPECT_EQ(pclose(p), 0) << text;
  EXPECT_NE(text.find(fmt::format("{} already complete", before)), std::string::npos) << text;
  EXPECT_NE(text.find("statistics (10 rows"), std::string::npos) << text;  // crane batch prints the table
  size_t name_width = 6;  // the metric column: as wide as the longest name
  const auto resumed = nlohmann::json::parse(ReadAll(out + "/summary.json"));
  for (const auto& [metric, v] : resumed["statistics"].items()) name_width = std::max(name_width, metric.size());
  EXPECT_NE(text.find(fmt::format("\n{:<{}} {:>6} ", "final_tip_z_m", name_width, 10)), std::string::npos) << text;
  std::printf("[ figures  ] killed after %d of 10 cases; resumed: %s", before,
              text.substr(0, text.find('\n') + 1).c_str());
  for (int i = 0; i < 10; ++i) {
    const std::string c = fmt::format("/case-{:04d}/run.csv", i);
    EXPECT_TRUE(ReadAll(ref.out_dir + c) == ReadAll(out + c)) << c;
  }
  EXPECT_EQ(ReadAll(ref.out_dir + "/summary.csv"), ReadAll(out + "/summary.csv"));
}

TEST(Batch, ShardsMergeToTheLocalTable) {
  const std::string d = Dir("batch_merge");
  const auto sweep = LoadSweep(SmallSweep(d, 5));
  RunBatch(sweep, BatchOptions{d + "/all", 2, {}, {}});
  RunBatch(sweep, BatchOptions{d + "/s1", 1, {1, 2}, {}});
  const auto m0 = MergeBatches({d + "/s1"}, d + "/partial");
  EXPECT_EQ(m0.missing.size(), 2u);  // shard 2 of 2 holds cases 1 and 3
  RunBatch(sweep, BatchOptions{d + "/s2", 1, {2, 2}, {}});
  const auto m = MergeBatches({d + "/s1", d + "/s2"}, d + "/merged");
  EXPECT_TRUE(m.missing.empty());
  EXPECT_TRUE(m.duplicates.empty());
  EXPECT_EQ(ReadAll(d + "/merged/summary.csv"), ReadAll(d + "/all/summary.csv"));
  EXPECT_EQ(ReadAll(d + "/merged/summary.json"), ReadAll(d + "/all/summary.json"));  // the statistics too
  const auto dup = MergeBatches({d + "/s1", d + "/all"}, d + "/dup");
  EXPECT_EQ(dup.duplicates.size(), 3u);
}

// A sweep with random draws: the same cases, rows and statistics unsharded on two workers as in
// two shards of one worker each, merged; the statistics are those of the rows.
// `crane batch` draws a product sweep's metrics over its keys: a line for one key, a heatmap for a
// grid of two (docs/scenario.md); a zip of two keys is not a grid and gets none.
TEST(Batch, ProductSweepsDrawTheirMetricsOverTheKeys) {
  // gnuplot is a tool the suite needs (scripts/setup.sh installs it): without it this fails, never skips.
  ASSERT_EQ(std::system("command -v gnuplot > /dev/null 2>&1"), 0)
      << "gnuplot is not on the PATH (package gnuplot-nox)";
  const std::string d = Dir("batch_sweep_plots");
  std::string base = kGood;
  base.replace(base.find("duration: 12"), 12, "duration: 9");  // settled: 5 s judged after the ringing
  Write(d, "base.yaml", base);
  auto run = [&](const std::string& name, const std::string& sweep) {
    const std::string file = Write(d, name + ".yaml", "base: base.yaml\n" + sweep);
    FILE* p =
        popen((std::string(CRANE_BIN) + " batch " + file + " --jobs 2 --out " + d + "/" + name + " 2>&1").c_str(), "r");
    std::string text;
    char buf[512];
    while (p && std::fgets(buf, sizeof buf, p)) text += buf;
    EXPECT_EQ(p ? pclose(p) : -1, 0) << text;
    return text;
  };
  auto pngs = [&](const std::string& name) {
    int n = 0;
    for (const auto& f : fs::directory_iterator(d + "/" + name))
      n += f.path().filename().string().rfind("sweep_", 0) == 0 && f.path().extension() == ".png";
    return n;
  };
  const std::string one = run("one", "product:\n  payload: [400, 581, 700]\n");
  EXPECT_NE(one.find("/one/sweep_damping_ratio.png"), std::string::npos) << one;
  EXPECT_EQ(ReadAll(d + "/one/sweep_static_deflection_mm.png").substr(0, 4), "\x89PNG");
  const std::string two = run("two", "product:\n  payload: [400, 700]\n  controller.k_pl: [0.01, 0.02]\n");
  EXPECT_EQ(ReadAll(d + "/two/sweep_damping_ratio.png").substr(0, 4), "\x89PNG") << two;
  EXPECT_EQ(pngs("two"), pngs("one")) << "one figure per metric either way";
  EXPECT_GE(pngs("two"), 5);
  const std::string zip = run("zip", "zip:\n  payload: [400, 700]\n  controller.k_pl: [0.01, 0.02]\n");
  EXPECT_EQ(pngs("zip"), 0) << zip;
}

// A plant is its MJCF file and plugin overrides: two bulk moduli crossed with two payloads are
// four cases on two plants, each compiled once (its reference runs on it too), whichever worker
// comes first; a field of the compiled model (flex_damping) is no plant of its own.
TEST(Batch, EachPlantIsCompiledOnce) {
  const std::string d = Dir("batch_plants");
  std::string base = kGood;
  base.replace(base.find("duration: 12"), 12, "duration: 3");  // the count, not the verdicts
  Write(d, "base.yaml", base);
  const std::string two_plants = "base: base.yaml\nproduct:\n  model_overrides.bulk_modulus: [1.4e9, 1.5e9]\n"
                                 "  payload: [300, 400]\n";
  const auto plants = RunBatch(LoadSweep(Write(d, "p.yaml", two_plants)), BatchOptions{d + "/p", 2, {}, {}});
  EXPECT_EQ(plants.total, 4);
  EXPECT_EQ(plants.plants, 2);
  EXPECT_EQ(plants.models_compiled, 2);
  const std::string one_plant = "base: base.yaml\nproduct:\n  model_overrides.flex_damping: [2e4, 3e4]\n"
                                "  payload: [300, 400]\n";
  const auto fields = RunBatch(LoadSweep(Write(d, "f.yaml", one_plant)), BatchOptions{d + "/f", 2, {}, {}});
  EXPECT_EQ(fields.plants, 1);
  EXPECT_EQ(fields.models_compiled, 1);
  // Resumed, nothing runs: no model is compiled (the plants are still counted).
  const auto again = RunBatch(LoadSweep(d + "/p.yaml"), BatchOptions{d + "/p", 2, {}, {}});
  EXPECT_EQ(again.skipped, 4);
  EXPECT_EQ(again.plants, 2);
  EXPECT_EQ(again.models_compiled, 0);
}

TEST(Batch, RandomSweepIsTheSameForJobsAndShards) {
  const std::string d = Dir("batch_random");
  std::string base = kGood;
  base.replace(base.find("duration: 12"), 12, "duration: 9");  // settled: 5 s judged after the ringing
  Write(d, "base.yaml", base);
  const std::string file = Write(d, "s.yaml",
                                 "base: base.yaml\nrandom:\n  count: 4\n  seed: 2026\n  keys:\n"
                                 "    payload: {uniform: [300, 700]}\n"
                                 "    model_overrides.flex_damping: {normal: [2.5e4, 2e3]}\n");
  const auto sweep = LoadSweep(file);
  const auto all = RunBatch(sweep, BatchOptions{d + "/all", 2, {}, {}});
  ASSERT_EQ(all.failed, 0);
  RunBatch(LoadSweep(file), BatchOptions{d + "/s1", 1, {1, 2}, {}});
  RunBatch(LoadSweep(file), BatchOptions{d + "/s2", 1, {2, 2}, {}});
  const auto m = MergeBatches({d + "/s2", d + "/s1"}, d + "/merged");
  EXPECT_TRUE(m.missing.empty());
  EXPECT_EQ(ReadAll(d + "/merged/summary.csv"), ReadAll(d + "/all/summary.csv"));
  EXPECT_EQ(ReadAll(d + "/merged/summary.json"), ReadAll(d + "/all/summary.json"));
  EXPECT_EQ(m.statistics, all.statistics);
  for (int i = 0; i < 4; ++i) {
    const std::string c = fmt::format("/case-{:04d}/run.csv", i);
    EXPECT_TRUE(ReadAll(d + "/all" + c) == ReadAll(d + (i % 2 ? "/s2" : "/s1") + c)) << c;
  }
  // The rows record the draws; the statistics are the rows'.
  const auto summary = nlohmann::ordered_json::parse(ReadAll(d + "/all/summary.json"));
  ASSERT_EQ(summary["rows"].size(), 4u);
  std::vector<double> z;
  for (int i = 0; i < 4; ++i) {
    const auto& row = summary["rows"][i];
    EXPECT_EQ(row["varied"]["payload"], sweep.cases[i].varied[0].second);
    z.push_back(row["final_tip_z_m"].get<double>());
  }
  const auto& st = summary["statistics"];
  EXPECT_EQ(summary["sweep"], "s");
  EXPECT_EQ(st["final_tip_z_m"]["count"], 4);
  EXPECT_DOUBLE_EQ(st["final_tip_z_m"]["mean"].get<double>(), (z[0] + z[1] + z[2] + z[3]) / 4);
  EXPECT_DOUBLE_EQ(st["final_tip_z_m"]["min"].get<double>(), *std::min_element(z.begin(), z.end()));
  EXPECT_EQ(st["static_deflection_mm"]["count"], 4);
  EXPECT_EQ(st["damping_ratio"]["count"], 4);
  // kGood's dynamic compensator is on, but its uncompensated reference still rings 7 s after the
  // impulse (zeta 0.04): no reduction can be measured against it, and each row says so.
  EXPECT_FALSE(st.contains("reduction_pct")) << st.dump();
  EXPECT_EQ(st["final_tip_range_mm"]["count"], 4);
  // final_tip_z_m, its range, static_deflection_mm, damping, the uncompensated damping, the gain and
  // its lower bound, settling, the ringing's and the bandpass's frequencies, the stiffness
  // adaptation's scale (1: off), simulated_s.
  EXPECT_EQ(st.size(), 12u) << st.dump();
  EXPECT_EQ(st["stiffness_scale"]["max"], 1.0);
  // Every gain a damping gain can be: no alias's zeta of 6e-11 (AFitThatWalksOffToAnAliasIsNotAMode).
  EXPECT_LT(st["damping_gain"]["max"].get<double>(), 100.0) << st.dump();
  for (const auto& row : summary["rows"]) {
    EXPECT_EQ(row["verdict"], "settled") << row.dump();
    EXPECT_NE(
        row["null_reasons"]["reduction_pct"].get<std::string>().find("the uncompensated reference run is not_settled"),
        std::string::npos);
    const double zeta = row["damping_ratio"], zeta0 = row["uncompensated_damping_ratio"];
    EXPECT_GT(zeta0, 0.0);
    EXPECT_GT(zeta, zeta0) << "the dynamic compensator damps";
    EXPECT_DOUBLE_EQ(row["damping_gain"].get<double>(), zeta / zeta0);
    EXPECT_NEAR(row["bandpass_omega_rad_s"].get<double>(), 7.177, 0.01) << "eq. 54 at x_t 3.288 m";
  }
  const double lo = st["static_deflection_mm"]["min"], hi = st["static_deflection_mm"]["max"];
  std::printf("[ figures  ] 4 random cases: static deflection %.2f to %.2f mm, damping ratio median %.4f\n", lo, hi,
              st["damping_ratio"]["median"].get<double>());
  EXPECT_GT(hi, lo) << "payloads from 300 to 700 kg deflect differently";
  // Shards drawn with another seed do not merge with these.
  fs::copy(d + "/s2", d + "/other");
  std::string manifest = ReadAll(d + "/other/manifest.json");
  manifest.replace(manifest.find("\"seed\": 2026"), 12, "\"seed\": 2027");
  Write(d + "/other", "manifest.json", manifest);
  try {
    MergeBatches({d + "/s1", d + "/other"}, d + "/mixed");
    ADD_FAILURE() << "merged shards of two seeds";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("drawn with seed 2027, not 2026"), std::string::npos) << e.what();
  }
  // `crane batch-merge` prints the table and draws one histogram per metric (gnuplot is required here;
  // its absence is checked below with a PATH that has none).
  FILE* p =
      popen((std::string(CRANE_BIN) + " batch-merge " + d + "/s1 " + d + "/s2 --out " + d + "/cli 2>&1").c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::string text;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p)) text += buf;
  EXPECT_EQ(pclose(p), 0) << text;
  EXPECT_NE(text.find("statistics (4 rows"), std::string::npos) << text;
  // The metric column as wide as the longest name: each row's count under "count".
  size_t name_width = 6;
  for (const auto& [metric, v] : st.items()) name_width = std::max(name_width, metric.size());
  EXPECT_NE(text.find(fmt::format("\n{:<{}} {:>6} ", "metric", name_width, "count")), std::string::npos) << text;
  EXPECT_NE(text.find(fmt::format("\n{:<{}} {:>6} ", "static_deflection_mm", name_width, 4)), std::string::npos)
      << text;
  EXPECT_EQ(ReadAll(d + "/cli/summary.json"), ReadAll(d + "/all/summary.json"));
  std::printf("[ figures  ] crane batch-merge:\n%s", text.c_str());
  EXPECT_EQ(std::system("command -v gnuplot > /dev/null 2>&1"), 0)
      << "gnuplot is not on the PATH (package gnuplot-nox)";
  // A histogram per metric that varies; a constant one is said instead (and gnuplot says nothing).
  int varying = 0;
  for (const auto& [metric, v] : st.items()) {
    const std::string png = ReadAll(d + "/cli/distribution_" + metric + ".png");
    if (v["min"] == v["max"]) {
      EXPECT_TRUE(png.empty()) << metric;
      EXPECT_NE(text.find(metric + " is "), std::string::npos) << text;
      EXPECT_NE(text.find("in all 4 cases: no " + d + "/cli/distribution_" + metric + ".png"), std::string::npos)
          << text;
      continue;
    }
    ++varying;
    EXPECT_EQ(png.substr(0, 4), "\x89PNG") << metric;
    EXPECT_NE(text.find("wrote " + d + "/cli/distribution_" + metric + ".png"), std::string::npos) << text;
  }
  EXPECT_EQ(text.find("arning"), std::string::npos) << text;
  int pngs = 0;
  for (const auto& f : fs::directory_iterator(d + "/cli")) pngs += f.path().extension() == ".png";
  EXPECT_EQ(pngs, varying);
  // Without gnuplot on the PATH: said, no plots, the tables written and exit code 0.
  p = popen(("env PATH=/nonexistent " + std::string(CRANE_BIN) + " batch-merge " + d + "/s1 " + d + "/s2 --out " + d +
             "/noplot 2>&1").c_str(), "r");
  ASSERT_NE(p, nullptr);
  text.clear();
  while (std::fgets(buf, sizeof buf, p)) text += buf;
  EXPECT_EQ(pclose(p), 0) << text;
  EXPECT_NE(text.find("gnuplot is not installed: no distribution plots"), std::string::npos) << text;
  EXPECT_NE(text.find("statistics (4 rows"), std::string::npos) << text;
  EXPECT_EQ(ReadAll(d + "/noplot/summary.json"), ReadAll(d + "/all/summary.json"));
  for (const auto& f : fs::directory_iterator(d + "/noplot")) EXPECT_NE(f.path().extension(), ".png") << f.path();
}

TEST(Batch, DivergingRunsAreRecordedAndTheBatchGoesOn) {
  // A crane whose flexible joint pushes instead of springing back: it runs away.
  const std::string d = Dir("batch_diverge");
  const fs::path mjcf = fs::path(DefaultModelPath()).parent_path();
  fs::copy_file(mjcf / "crane.xml", fs::path(d) / "crane.xml");
  std::string structure = ReadAll((mjcf / "crane_structure.xml").string());
  const auto at = structure.find("stiffness=\"1.604e6\"");
  ASSERT_NE(at, std::string::npos);
  structure.replace(at, 19, "stiffness=\"-5e8\"");
  Write(d, "crane_structure.xml", structure);
  Write(d, "bad.yaml", std::string(kGood) + "model: crane.xml\n");
  Write(d, "good.yaml", kGood);
  const auto sweep = LoadSweep(Write(d, "s.yaml", "base: bad.yaml\nproduct:\n  payload: [300, 581]\n"));
  const auto r = RunBatch(sweep, BatchOptions{d + "/out", 2, {}, {}});
  EXPECT_EQ(r.failed, 2);
  ASSERT_EQ(r.rows.size(), 2u);
  for (const auto& row : r.rows) {
    EXPECT_FALSE(row["ok"].get<bool>());
    EXPECT_EQ(row["verdict"], "diverged") << row.dump();
    const std::string why = row["failure"].get<std::string>();
    EXPECT_TRUE(why.find("past its stop") != std::string::npos || why.find("MuJoCo warning") != std::string::npos)
        << why;
    EXPECT_FALSE(fs::exists(d + "/out/" + row["case"].get<std::string>() + "/run.csv")) << "no CSV of a failed run";
  }
  // The good crane in the same folder structure still runs.
  const auto ok = RunBatch(LoadSweep(Write(d, "g.yaml", "base: good.yaml\n")), BatchOptions{d + "/ok", 1, {}, {}});
  EXPECT_EQ(ok.failed, 0);
}

}  // namespace
}  // namespace crane::sim
