// The compensator in lockstep with the simulated crane: the paper's
// experiments and the acceptance figures, measured; tolerances stated.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include "controller/estimator/campaign_file.h"
#include "controller/estimator/training.h"
#include "controller/kinematics/paper_paths.h"
#include "scenario/scenario.h"
#include "studies/campaign_evaluation.h"
#include "studies/virtual_campaign.h"
#include "sim/model.h"
#include "metrics/deflection.h"
#include "studies/experiments.h"
#include "studies/run_metrics.h"

namespace crane::sim {
using namespace crane::studies;  // the runs and measurements on the plant
namespace {

ExperimentReport RunNamed(const std::string& name, std::function<void(ExperimentOptions&)> edit = {}) {
  ExperimentOptions o;
  o.name = name;
  if (edit) edit(o);
  return RunExperiment(o);
}

double Reduction(const ExperimentReport& r) { return r.summary["reduction_pct"].get<double>(); }

// 1. Section 7: the static deflection at the laboratory path's end.
// The settled tip's range: max - min over the last 5 s, in mm; NaN for a failed run.
TEST(Metrics, FinalTipRangeIsTheSettledWindowsSpread) {
  RunResult r;
  r.completed = true;
  for (int k = 0; k <= 1000; ++k) {  // 10 s at 100 Hz
    r.time.push_back(k * 0.01);
    r.tip_z.push_back(k < 400 ? 1.0 : 3.0 + 0.002 * std::sin(k * 0.3));  // a large step before the window
  }
  EXPECT_NEAR(FinalTipRangeMm(r), 4.0, 0.01);  // +-2 mm about 3 m, sampled densely
  EXPECT_NEAR(FinalTipZ(r), 3.0, 2e-4);
  r.completed = false;
  EXPECT_TRUE(std::isnan(FinalTipRangeMm(r)));
}

// The motion's metrics on signals whose answer is known: a run 3 mm above its unloaded run plus a
// 4 mm sine in z, 1 mm below in x, over [3, 13] s of a 20 s run; outside the window a 1 m error
// that must not count.
TEST(Metrics, MotionDeviationOnKnownSignals) {
  RunResult run, unloaded;
  for (int k = 0; k <= 2000; ++k) {
    const double t = k * 0.01;
    const bool inside = t >= 3.0 - 1e-9 && t <= 13.0 + 1e-9;
    for (RunResult* r : {&run, &unloaded}) r->time.push_back(t);
    unloaded.tip_z.push_back(2.0 + 0.1 * t), unloaded.tip_x.push_back(8.0 - 0.05 * t);
    run.tip_z.push_back(unloaded.tip_z.back() + (inside ? 3e-3 + 4e-3 * std::sin(2.0 * M_PI * 0.5 * t) : 1.0));
    run.tip_x.push_back(unloaded.tip_x.back() + (inside ? -1e-3 : 1.0));
  }
  const auto m = CompareMotion(Trace(run, "this run"), Trace(unloaded, "the unloaded run"), 3.0, 13.0);
  ASSERT_TRUE(m.null.empty()) << m.null;
  EXPECT_NEAR(m.max_z_mm, 7.0, 1e-6);  // 3 + 4 at the sine's crests (t = 0.5 + 2 k s, on the grid)
  EXPECT_NEAR(m.signed_max_z_mm, 7.0, 1e-6);
  EXPECT_NEAR(std::remainder(m.max_z_at_s - 0.5, 2.0), 0.0, 1e-9);
  EXPECT_NEAR(m.rms_z_mm, std::sqrt(9.0 + 8.0), 0.05);  // sqrt(3^2 + 4^2 / 2), over five whole periods
  EXPECT_NEAR(m.max_x_mm, 1.0, 1e-9);
  EXPECT_NEAR(m.rms_x_mm, 1.0, 1e-9);
  // What cannot be measured is null, with the reason.
  EXPECT_FALSE(CompareMotion(Trace(run, "this run"), Trace(unloaded, "u"), 13.0, 3.0).null.empty());
  RunResult short_run = run;
  short_run.time.resize(1000), short_run.tip_x.resize(1000), short_run.tip_z.resize(1000);  // ends at 9.99 s
  const auto cut = CompareMotion(Trace(short_run, "this run"), Trace(unloaded, "u"), 3.0, 13.0);
  EXPECT_TRUE(std::isnan(cut.max_z_mm));
  EXPECT_NE(cut.null.find("this run ended at 9.99 s"), std::string::npos) << cut.null;
  RunResult shifted = unloaded;
  for (double& t : shifted.time) t += 0.005;
  EXPECT_NE(CompareMotion(Trace(run, "r"), Trace(shifted, "u"), 3.0, 13.0).null.find("not on one grid"),
            std::string::npos);
}

TEST(Experiment, LabPathDeflectionReducedByAtLeast97Percent) {
  const auto r = RunNamed("lab-path");
  ASSERT_TRUE(r.ok);
  const auto& d = r.summary["static_deflection_mm"];
  std::printf("[ figures  ] lab-path: uncompensated %.2f mm, compensated %.2f mm, reduction %.2f%% (paper 56.8, 5.7, "
              "90%%); %.0fx real time\n",
              d["uncompensated"].get<double>(), d["compensated"].get<double>(), Reduction(r),
              r.summary["realtime_factor"].get<double>());
  EXPECT_NEAR(d["uncompensated"].get<double>(), 56.8, 0.05 * 56.8);
  EXPECT_GE(Reduction(r), 97.0);
  // During the motion (docs/controller.md, "During the motion"): the paper's bandpass alone left the
  // tip 26 mm above the unloaded run's, the load pressure model 7.2 mm. A bound against a return of
  // the bias, not issue 24's target (5 mm, not met yet).
  const auto& m = r.summary["motion"];
  std::printf("[ figures  ] lab-path during the motion: max |dz| %.2f mm, RMS %.2f mm (uncompensated %.2f, %.2f)\n",
              m["compensated"]["max_z_mm"].get<double>(), m["compensated"]["rms_z_mm"].get<double>(),
              m["uncompensated"]["max_z_mm"].get<double>(), m["uncompensated"]["rms_z_mm"].get<double>());
  EXPECT_LT(m["compensated"]["max_z_mm"].get<double>(), 10.0);
  EXPECT_LT(m["compensated"]["rms_z_mm"].get<double>(), 5.0);
}

// 1. Other paths inside the trained workspace, and other payloads with the
// 581 kg estimator (through its payload model).
TEST(Experiment, ReductionHoldsOnOtherPathsAndPayloads) {
  struct Case {
    const char* what;
    kinematics::CylinderPositions from, to;
    double payload;
  };
  const Case cases[] = {
      {"up and out", {0.35, 0.55, 2.2}, {0.55, 0.70, 4.2}, 581.0},
      {"down and in", {0.55, 0.70, 4.3}, {0.36, 0.56, 2.5}, 581.0},
      {"lab path, 400 kg", controller::kLabPathStart, controller::kLabPathEnd, 400.0},
  };
  for (const auto& k : cases) {
    const auto r = RunNamed("lab-path", [&](ExperimentOptions& o) {
      o.from = k.from;
      o.to = k.to;
      o.payload_kg = k.payload;
    });
    ASSERT_TRUE(r.ok) << k.what;
    std::printf("[ figures  ] %s: uncompensated %.2f mm, compensated %.2f mm, reduction %.2f%%\n", k.what,
                r.summary["static_deflection_mm"]["uncompensated"].get<double>(),
                r.summary["static_deflection_mm"]["compensated"].get<double>(), Reduction(r));
    EXPECT_GE(Reduction(r), 90.0) << k.what;
  }
}

// 2. The dynamic compensator at least triples the damping ratio and at least
// halves the settling time after a load impulse.
TEST(Experiment, DynamicCompensatorTriplesDampingAndHalvesSettling) {
  for (const char* name : {"impulse", "sim-path"}) {
    const auto r = RunNamed(name);
    ASSERT_TRUE(r.ok) << name;
    const auto& z = r.summary["damping_ratio"];
    const auto& t = r.summary["settling_time_s"];
    std::printf("[ figures  ] %s: damping ratio %.3f -> %.3f, settling %.2f s -> %.2f s\n", name,
                z["off"].get<double>(), z["on"].get<double>(), t["off"].get<double>(), t["on"].get<double>());
    EXPECT_GE(z["on"].get<double>(), 3.0 * z["off"].get<double>()) << name;
    EXPECT_LE(t["on"].get<double>(), 0.5 * t["off"].get<double>()) << name;
  }
}

// Frequency identification (not in the paper) on a plant eq. 54 does not describe: the flexible
// joint 20% softer. One short impulse case (14 s: the impulse at 2 s, 12 s of ringing).
TEST(Experiment, IdentifiesTheFirstModeOfASofterCraneAndHoldsWhenDamped) {
  const auto r = RunNamed("impulse", [](ExperimentOptions& o) {
    o.flex_scale = 0.8;
    o.frequency_identification = true;
    o.duration_s = 14.0;
  });
  ASSERT_TRUE(r.completed);  // the uncompensated ringing has not settled in 12 s: the verdict says so
  const auto& f = r.summary["first_mode"];
  std::printf("[ figures  ] impulse, flex x0.8: plant %.3f rad/s, eq. 54 %.3f (%+.1f%%), identified %.3f (%+.2f%%, %d "
              "periods)\n",
              f["plant_rad_s"].get<double>(), f["eq54_rad_s"].get<double>(), f["eq54_error_pct"].get<double>(),
              f["identified_rad_s"]["off"].get<double>(), f["identified_error_pct"]["off"].get<double>(),
              f["identified_updates"]["off"].get<int>());
  EXPECT_NEAR(f["flex_stiffness_n_m_per_rad"].get<double>(), 0.8 * 1.604e6, 1.0);
  ASSERT_GT(f["eq54_error_pct"].get<double>(), 5.0) << "eq. 54 must be off for the case to mean anything";
  // The uncompensated ringing: identified within 1% of the plant's linearized mode.
  EXPECT_GE(f["identified_updates"]["off"].get<int>(), 4);
  EXPECT_NEAR(f["identified_error_pct"]["off"].get<double>(), 0.0, 1.0);
  // The compensated run leaves no steady ringing to identify: it holds eq. 54, and damps as much as with it.
  EXPECT_EQ(f["identified_rad_s"]["on"].get<double>(), f["eq54_rad_s"].get<double>());
  const auto eq54 = RunNamed("impulse", [](ExperimentOptions& o) {
    o.flex_scale = 0.8;
    o.duration_s = 14.0;
  });
  ASSERT_TRUE(eq54.completed);
  EXPECT_EQ(r.summary["damping_ratio"]["on"].get<double>(), eq54.summary["damping_ratio"]["on"].get<double>());
}

// 3. No growing oscillation over 120 s with compensation.
TEST(Experiment, CompensatedRunsDoNotOscillateOver120s) {
  for (const char* name : {"lab-path", "sim-path"}) {
    ExperimentOptions o;
    o.name = name;
    o.duration_s = 120.0;
    auto specs = ExperimentRuns(o);
    const RunSpec& spec = specs.back();  // payload and both compensators
    ASSERT_TRUE(spec.controller.static_compensation && spec.controller.dynamic_compensation);
    const auto est = controller::DeflectionEstimator::Load(DefaultWeightsPath());
    const auto run = RunLockstep(DefaultModelPath(), spec, &est, "");
    ASSERT_TRUE(run.completed) << run.failure;
    EXPECT_TRUE(run.verdict.ok()) << name << ": " << run.verdict.reason;
    const double zf = metrics::FinalValue(run.time, run.tip_z, 10.0);
    auto swing = [&](double a, double b) {
      double m = 0;
      for (size_t i = 0; i < run.time.size(); ++i)
        if (run.time[i] >= a && run.time[i] < b) m = std::max(m, std::abs(run.tip_z[i] - zf));
      return m;
    };
    std::printf("[ figures  ] %s compensated: tip swing 40-60 s %.3f mm, 100-120 s %.3f mm\n", name,
                swing(40, 60) * 1e3, swing(100, 120.01) * 1e3);
    EXPECT_LE(swing(100, 120.01), swing(40, 60) + 1e-4) << name;
    EXPECT_LT(swing(100, 120.01), 1e-3) << name;
  }
}

std::string ReadAll(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// 4. The same experiment twice gives byte-identical CSVs, whatever the parallelism.
TEST(Experiment, ByteIdenticalCsvForOneAndTwoJobs) {
  const auto base = std::filesystem::path(::testing::TempDir()) / "determinism";
  std::vector<std::string> dirs;
  for (int jobs : {1, 2}) {
    const auto dir = (base / std::to_string(jobs)).string();
    std::filesystem::create_directories(dir);
    const auto r = RunNamed("sim-path", [&](ExperimentOptions& o) {
      o.out_dir = dir;
      o.jobs = jobs;
    });
    ASSERT_TRUE(r.ok);
    dirs.push_back(dir);
  }
  for (const char* run : {"unloaded", "uncompensated", "compensated"}) {
    const std::string name = std::string("sim-path_") + run + ".csv";
    const std::string a = ReadAll(dirs[0] + "/" + name), b = ReadAll(dirs[1] + "/" + name);
    EXPECT_GT(a.size(), 100000u) << name;
    EXPECT_TRUE(a == b) << name << " differs between --jobs 1 and 2";
    EXPECT_FALSE(std::filesystem::exists(dirs[0] + "/" + name + ".tmp"));
  }
}

// The rows of two campaigns agree to the CSV's last digits (9 decimals of a
// metre, 0.1 Pa).
void ExpectSameRows(const std::vector<controller::Measurement>& fresh,
                    const std::vector<controller::Measurement>& committed) {
  ASSERT_LE(fresh.size(), committed.size());
  double worst_m = 0, worst_p = 0;
  for (size_t i = 0; i < fresh.size(); ++i) {
    ASSERT_EQ(fresh[i].point, committed[i].point);
    ASSERT_EQ(fresh[i].payload_kg, committed[i].payload_kg);
    const auto &f = fresh[i], &c = committed[i];
    worst_m = std::max({worst_m, std::abs(f.tip_x - c.tip_x), std::abs(f.tip_z - c.tip_z), std::abs(f.x_m - c.x_m),
                        std::abs(f.x_k - c.x_k), std::abs(f.x_t - c.x_t)});
    worst_p = std::max({worst_p, std::abs(f.p_a_main - c.p_a_main), std::abs(f.p_b_main - c.p_b_main)});
  }
  EXPECT_LT(worst_m, 1e-8);
  EXPECT_LT(worst_p, 0.1);
}

// `crane train` on the committed campaign gives the committed weights.
void ExpectWeightsRetrain(const std::vector<controller::Measurement>& committed, const std::string& weights) {
  std::vector<controller::Sample> train, held;
  controller::SplitHeldOut(controller::DeflectionSamples(committed, 581.0, "committed campaign"), 7, train, held);
  controller::TrainingOptions t;
  t.payload_kg = 581.0;
  const auto e = controller::Train(train, held, t);
  const auto kept = controller::DeflectionEstimator::Load(weights);
  std::printf("[ figures  ] %s retrained: held-out RMS %.3f mm (committed %.3f mm), max %.3f mm, %zu members\n",
              weights.c_str(), e.info().held_out_rms_mm, kept.info().held_out_rms_mm, e.info().held_out_max_mm,
              e.members().size());
  ASSERT_EQ(kept.members().size(), e.members().size());
  EXPECT_LT(e.info().held_out_rms_mm, 1.5);
  double worst = 0;
  for (const auto* set : {&train, &held})
    for (const auto& s : *set) worst = std::max(worst, (e.Estimate(s.x) - kept.Estimate(s.x)).norm());
  // The same training gives the same estimator bit for bit on one machine, but not across machines:
  // glibc picks sin, cos and exp by the CPU's features (FMA, AVX2, AVX-512), an ulp apart, and
  // Levenberg-Marquardt from 32 initial weights amplifies that as a change of seed would: a member
  // may end in another minimum. Measured against weights trained on another machine, on an AMD
  // EPYC with AVX-512: the noise-free campaign's estimate moves by 6.9e-7 m, the realistic one's
  // by 9.5e-5 m (held-out RMS 0.805 against 0.808 mm). So the check is the training's own
  // resolution: held-out RMS within 2% and no estimate farther than a quarter of it.
  const double rms = kept.info().held_out_rms_mm;
  std::printf("[ figures  ] largest difference from the committed estimate: %.3g m (%.1f%% of its held-out RMS)\n",
              worst, 100.0 * worst * 1e3 / rms);
  EXPECT_NEAR(e.info().held_out_rms_mm, rms, 0.02 * rms);
  EXPECT_LT(worst * 1e3, 0.25 * rms);
}

// The committed data (data/) is what the project's commands produce:
//   crane calibrate --csv data/campaign_581kg.csv
//   crane train data/campaign_581kg.csv --weights-out data/estimator_581kg.json
TEST(Experiment, CommittedCampaignAndWeightsRegenerate) {
  const std::string data = std::filesystem::path(DefaultWeightsPath()).parent_path().string();
  const auto committed = controller::ReadCampaign(data + "/campaign_581kg.csv");
  const auto fresh = RunCampaign(DefaultModelPath(), CampaignOptions{});
  ASSERT_EQ(fresh.size(), committed.size());
  ExpectSameRows(fresh, committed);
  ExpectWeightsRetrain(committed, DefaultWeightsPath());
}

//   crane calibrate --realistic --csv data/campaign_581kg_realistic.csv
//   crane train data/campaign_581kg_realistic.csv --weights-out data/estimator_581kg_realistic.json
// The whole campaign takes minutes; a pose's readings depend only on its
// Halton index (its drive starts at the pose before), so its first poses are
// run here and compared row by row, and the training is repeated in full.
TEST(Experiment, CommittedRealisticCampaignAndWeightsRegenerate) {
  const std::string data = std::filesystem::path(DefaultWeightsPath()).parent_path().string();
  const auto committed = controller::ReadCampaign(data + "/campaign_581kg_realistic.csv");
  ASSERT_EQ(committed.size(), 800u);
  CampaignOptions c;
  c.points = 6;
  c = RealisticCampaign(c, scenario::LoadScenario(RealisticSensorsFile()).run.sensors);
  const auto fresh = RunCampaign(DefaultModelPath(), c);
  ASSERT_EQ(fresh.size(), 12u);
  ExpectSameRows(fresh, committed);
  ExpectWeightsRetrain(committed, data + "/estimator_581kg_realistic.json");
}

}  // namespace
}  // namespace crane::sim
