// Verdicts and specs on real runs: a configuration that hunts is called a
// limit cycle, the payload-adaptation configurations that swung settle now, a
// sweep's spec lists the cases out of it and `crane batch` exits 1.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "studies/batch.h"
#include "tests/test_files.h"
#include "studies/lockstep.h"
#include "studies/run_metrics.h"
#include "studies/experiments.h"

namespace crane::studies {
namespace {

namespace fs = std::filesystem;

using test::Dir;
using test::ReadAll;
using test::Write;

// The configurations base (section 7's path, an impulse after it) with `controller` lines added.
RunResult RunConfiguration(const std::string& controller, double payload, const std::string& extra = "") {
  YAML::Node n = YAML::LoadFile(ScenarioDir() + "/configurations/base.yaml");
  const YAML::Node more = YAML::Load(controller);
  for (const auto& kv : more) n["controller"][kv.first.Scalar()] = kv.second;
  if (!extra.empty()) {
    const YAML::Node e = YAML::Load(extra);
    for (const auto& kv : e) n[kv.first.Scalar()] = kv.second;
  }
  n["payload"] = payload;
  const auto sc = scenario::ParseScenario(n, "configurations", ScenarioDir() + "/configurations");
  const auto est = scenario::EstimatorFor(sc);
  return RunLockstep(sim::DefaultModelPath(), sc.run, est ? &*est : nullptr, "");
}

// The configuration that swung by 0.7 m (static compensation and payload adaptation on, the
// dynamic compensator off), at the payloads it swung at and on both loops' settings: settled.
TEST(Configurations, PayloadAdaptationWithoutTheDynamicCompensatorSettles) {
  for (double payload : {581.0, 700.0}) {
    for (const char* loops : {"{ki: [0, 0, 0], transition: 0.001}", "{}"}) {
      const std::string c = fmt::format("{{static_compensation: true, dynamic_compensation: false, "
                                        "payload_adaptation: true}}");
      YAML::Node both = YAML::Load(c);
      for (const auto& kv : YAML::Load(loops)) both[kv.first.Scalar()] = kv.second;
      YAML::Emitter e;
      e << YAML::Flow << both;
      const RunResult r = RunConfiguration(e.c_str(), payload);
      ASSERT_TRUE(r.completed) << r.failure;
      EXPECT_EQ(r.verdict.verdict, metrics::Verdict::kSettled)
          << payload << " kg, " << loops << ": " << r.verdict.reason;
      std::printf("[ figures  ] %.0f kg %s: %s, tip range %.3f mm\n", payload, loops,
                  metrics::VerdictName(r.verdict.verdict), FinalTipRangeMm(r));
    }
  }
}

// A real hunting crane: eq. 66 as a relay (u~ 0.001) over valves 30% narrower than the Table 6
// it inverts, proportional loops (measured: the telescope hunts, tip x +-6 mm at 1.3 s). The
// verdict must call it a limit cycle, with its amplitude and period. 120 s: with the ensemble
// estimator the compensated run still carries a slow decaying wave at 80 s (x0.83 per 10.65 s,
// "not settled", rightly); its unloaded and uncompensated runs hunt at 80 s already.
TEST(Configurations, ARelayOverANarrowerValveIsALimitCycle) {
  const RunResult r = RunConfiguration("{static_compensation: true, dynamic_compensation: true, ki: [0, 0, 0], "
                                       "transition: 0.001}",
                                       581.0, "{model_overrides: {deadband_scale: 0.7}, duration: 120}");
  ASSERT_TRUE(r.completed) << r.failure;
  EXPECT_EQ(r.verdict.verdict, metrics::Verdict::kLimitCycle) << r.verdict.reason;
  EXPECT_GT(r.verdict.amplitude, 1e-3);
  EXPECT_GT(r.verdict.period, 0.1);
  std::printf("[ figures  ] deadband 0.8, relay: %s: %s\n", metrics::VerdictName(r.verdict.verdict),
              r.verdict.reason.c_str());
}

// A spec: each case passes or fails it, summary.json lists those out of it, crane batch exits 1.
TEST(Spec, CasesOutOfSpecAreListedAndTheBatchExitsOne) {
  const std::string d = Dir("spec_batch");
  const std::string sweep = Write(d, "s.yaml",
                                  "base: " + ScenarioDir() + "/lab-path/compensated.yaml\n"
                                  "spec:\n"
                                  "  reduction_pct: {min: 99.9}\n"
                                  "  verdict: settled\n"
                                  "product:\n"
                                  "  controller.preset: [recommended, paper]\n");
  FILE* p = popen(fmt::format("{} batch {} --out {}/out --jobs 2 2>&1", CRANE_BIN, sweep, d).c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::string text;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p)) text += buf;
  const int status = pclose(p);
  EXPECT_EQ(WEXITSTATUS(status), 1) << text;
  EXPECT_NE(text.find("2 of 2 cases out of spec:"), std::string::npos) << text;
  EXPECT_NE(text.find("case-0001: reduction_pct"), std::string::npos) << text;
  EXPECT_NE(text.find("verdicts: settled 2 limit_cycle 0"), std::string::npos) << text;
  const auto summary = nlohmann::json::parse(ReadAll(d + "/out/summary.json"));
  EXPECT_EQ(summary["out_of_spec"]["count"], 2);
  EXPECT_EQ(summary["verdicts"]["settled"], 2);
  for (const auto& row : summary["rows"]) {
    EXPECT_FALSE(row["in_spec"].get<bool>());
    EXPECT_NE(row["spec_failures"].get<std::string>().find("reduction_pct"), std::string::npos);
  }
  // The same sweep with a spec both meet passes and exits 0.
  const std::string loose = Write(d, "l.yaml",
                                  "base: " + ScenarioDir() + "/lab-path/compensated.yaml\n"
                                  "spec:\n  reduction_pct: {min: 50}\n"
                                  "product:\n  controller.preset: [recommended, paper]\n");
  EXPECT_EQ(WEXITSTATUS(std::system(
                fmt::format("{} batch {} --out {}/out2 --jobs 2 >/dev/null 2>&1", CRANE_BIN, loose, d).c_str())),
            0);
  // A bound on the batch's statistics: every case meets its own bound, the median does not (the
  // paper's configuration's 61% beside ours' 99%: a median of about 80%), and the batch exits 1.
  const std::string median = Write(d, "m.yaml",
                                   "base: " + ScenarioDir() + "/lab-path/compensated.yaml\n"
                                   "spec:\n  reduction_pct: {min: 50, median: {min: 90}, p5: {max: 100}}\n"
                                   "product:\n  controller.preset: [recommended, paper]\n");
  FILE* q = popen(fmt::format("{} batch {} --out {}/out3 --jobs 2 2>&1", CRANE_BIN, median, d).c_str(), "r");
  ASSERT_NE(q, nullptr);
  std::string mtext;
  while (std::fgets(buf, sizeof buf, q)) mtext += buf;
  EXPECT_EQ(WEXITSTATUS(pclose(q)), 1) << mtext;
  EXPECT_NE(mtext.find("0 of 2 cases out of spec"), std::string::npos) << mtext;
  EXPECT_NE(mtext.find("the batch's statistics out of spec: median of reduction_pct 8"), std::string::npos) << mtext;
  EXPECT_EQ(mtext.find("p5 of reduction_pct"), std::string::npos) << "p5 is within its bound: " << mtext;
  const auto ms = nlohmann::json::parse(ReadAll(d + "/out3/summary.json"));
  ASSERT_EQ(ms["out_of_spec"]["statistics"].size(), 1u) << ms["out_of_spec"].dump();
  // A merge of the batch's folder checks the statistics with the sweep's spec, from its manifest.
  EXPECT_EQ(WEXITSTATUS(std::system(
                fmt::format("{} batch-merge {}/out3 --out {}/merged >/dev/null 2>&1", CRANE_BIN, d, d).c_str())),
            1);
  const auto merged = nlohmann::json::parse(ReadAll(d + "/merged/summary.json"));
  EXPECT_EQ(merged["out_of_spec"]["statistics"], ms["out_of_spec"]["statistics"]);
}

TEST(Spec, ABadSpecIsAnErrorNamingTheLineAndKey) {
  const std::string d = Dir("spec_bad");
  const std::string base = "base: " + ScenarioDir() + "/lab-path/compensated.yaml\n";
  const std::pair<std::string, std::string> cases[] = {
      {"spec:\n  reduction: {min: 90}\n", ":5: spec.reduction: unknown metric"},
      {"spec:\n  reduction_pct: {least: 90}\n",
       ":5: spec.reduction_pct.least: unknown key (min, max, or a statistic: p5, median, p95, mean)"},
      {"spec:\n  reduction_pct: {p95: {most: 90}}\n", ":5: spec.reduction_pct.p95.most: unknown key (min, max)"},
      {"spec:\n  reduction_pct: {p95: 90}\n", ":5: spec.reduction_pct.p95: expected {min: X, max: Y}"},
      {"spec:\n  reduction_pct: {median: {min: 95, max: 90}}\n", ":5: spec.reduction_pct.median: min is above max"},
      {"spec:\n  reduction_pct: {min: 95, max: 90}\n", ":5: spec.reduction_pct: min is above max"},
      {"spec:\n  verdict: fine\n", ":5: spec.verdict: 'fine' is not a verdict"},
      {"spec:\n  reduction_pct: {min: high}\n", ":5: spec.reduction_pct.min: expected a number"},
  };
  for (const auto& [text, want] : cases) {
    try {
      LoadSweep(Write(d, "s.yaml", base + "product:\n  payload: [581]\n" + text));
      ADD_FAILURE() << "accepted: " << text;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(want), std::string::npos) << e.what();
    }
  }
}

// A metric the run cannot determine is null with its reason: the reduction over a deflection
// inside the verdict band (a 0.581 kg payload).
TEST(Metrics, AReductionOverADeflectionInsideTheBandIsNullWithItsReason) {
  ExperimentOptions o;
  o.name = "lab-path";
  o.payload_kg = 0.581;
  const auto r = RunExperiment(o);
  EXPECT_TRUE(r.summary["reduction_pct"].is_null()) << r.summary.dump();
  const std::string why = r.summary["null_reasons"]["reduction_pct"];
  EXPECT_NE(why.find("within the verdict band"), std::string::npos) << why;
}

// A run too short for its window after its last event is not settled, and its settling time is
// null rather than the run's length (the impulse experiment cut to 6 s).
TEST(Metrics, ATruncatedImpulseRunIsNotSettledAndItsSettlingTimeIsNull) {
  ExperimentOptions o;
  o.name = "impulse";
  o.duration_s = 6.0;
  const auto r = RunExperiment(o);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.summary["runs"][0]["verdict"], "not_settled");
  EXPECT_TRUE(r.summary["settling_time_s"]["off"].is_null()) << r.summary.dump();
  EXPECT_TRUE(r.summary["null_reasons"].contains("settling_time_s.off"));
}

// Replayed from a batch (Batch.RandomSweepIsTheSameForJobsAndShards) that reported an uncompensated
// zeta of 6e-11 at 8e10 rad/s, a damping gain of 1.2e10: the two-mode fit had walked off to an alias
// of the 100 Hz samples. The same crane run 20 s long (zeta 0.0478 at 8.04 rad/s when found) is the
// reference: the 9 s run must agree with it.
TEST(Metrics, ADampingFitThatWalksOffToAnAliasIsNotAMode) {
  YAML::Node n = YAML::Load(
      "name: alias\npayload: 357.331676541\nduration: 9\npath:\n  from: [0.395, 0.6151, 3.288]\n"
      "impulses:\n  - {time: 2, duration: 0.1, force: 4000}\n"
      "controller:\n  position_control: false\n  dynamic_compensation: false\n"
      "model_overrides:\n  bulk_modulus: 1.5e9\n  flex_damping: 26506.4517223\n");
  auto sc = scenario::ParseScenario(n, "alias", ScenarioDir());
  const RunResult r = RunLockstep(sim::DefaultModelPath(), sc.run, nullptr, "");
  const DecayFit f = ImpulseDecay(r, sc.run);
  sc.run.duration = 20.0;
  const DecayFit longer = ImpulseDecay(RunLockstep(sim::DefaultModelPath(), sc.run, nullptr, ""), sc.run);
  ASSERT_TRUE(std::isfinite(longer.damping_ratio)) << longer.damping_reason;
  ASSERT_TRUE(std::isfinite(f.damping_ratio)) << f.damping_reason;
  EXPECT_NEAR(f.damping_ratio, longer.damping_ratio, 0.05 * longer.damping_ratio);
  EXPECT_NEAR(f.omega_d, longer.omega_d, 0.01 * longer.omega_d);
  if (std::isfinite(f.second_omega_d)) {
    EXPECT_LT(f.second_omega_d, 50.0 * M_PI) << "half the Nyquist frequency";
  }
}

}  // namespace
}  // namespace crane::studies
