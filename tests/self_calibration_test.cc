// Each crane calibrated on itself (studies/self_calibration.h, issue 23 part 3): a crane that is not
// the nominal one, calibrated on itself, is compensated better than with the shipped estimator; a
// batch calibrates each crane once, in the shard that runs its cases, and another sweep over the
// same cranes reads the calibrations back; the key is the crane, not the controller.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>

#include "core/errors.h"
#include "scenario/scenario.h"
#include "studies/batch.h"
#include "studies/self_calibration.h"
#include "tests/test_files.h"

namespace crane::studies {
namespace {

namespace fs = std::filesystem;
using test::Dir;
using test::Write;
using scenario::ScenarioDir;

std::vector<std::string> Folders(const std::string& dir) {
  std::vector<std::string> out;
  if (!fs::exists(dir)) return out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

// The lab path's compensated run on a crane 20% stiffer than the MJCF's (beyond the imperfection
// set's 5%): the shipped estimator, trained on the nominal crane, overestimates its deflection; the
// same crane calibrated on itself (a short noise-free campaign) does not.
TEST(SelfCalibration, AStifferCraneCalibratedOnItselfLeavesLessResidual) {
  const std::string d = Dir("self_calibration_stiff");
  const auto sweep = LoadSweep(Write(d, "s.yaml",
                                     "base: " + ScenarioDir() + "/lab-path/compensated.yaml\n"
                                     "set:\n"
                                     "  model_overrides.flex_stiffness: 1.925e6\n"
                                     "  calibration.points: 60\n"
                                     "  calibration.settle_s: 2\n"
                                     "product:\n"
                                     "  calibration.campaign: [none, noise-free]\n"));
  BatchOptions o;
  o.out_dir = d + "/out";
  o.jobs = 2;
  const auto r = RunBatch(sweep, o);
  ASSERT_EQ(r.rows.size(), 2u);
  const auto& shipped = r.rows[0];
  const auto& own = r.rows[1];
  ASSERT_TRUE(shipped.value("ok", false)) << shipped.dump();
  ASSERT_TRUE(own.value("ok", false)) << own.dump();
  EXPECT_FALSE(shipped.contains("calibration"));
  ASSERT_TRUE(own.contains("calibration"));
  const std::vector<std::string> one{own["calibration"]["id"].get<std::string>()};
  EXPECT_EQ(Folders(o.out_dir + "/calibrations"), one);
  for (const char* f : {"key.yaml", "campaign.csv", "estimator.json"})
    EXPECT_TRUE(fs::exists(fs::path(own["calibration"]["weights"].get<std::string>()).parent_path() / f)) << f;
  const double a = shipped["static_deflection_mm"].get<double>(), b = own["static_deflection_mm"].get<double>();
  std::printf("[ figures  ] 20%% stiffer crane, lab path residual: shipped estimator %.3f mm, calibrated on itself "
              "%.3f mm (reduction %.2f%% / %.2f%%)\n",
              a, b, shipped["reduction_pct"].get<double>(), own["reduction_pct"].get<double>());
  EXPECT_LT(std::abs(b), 0.5 * std::abs(a));
}

const char* kTwoCranes =
    "set:\n"
    "  calibration.campaign: noise-free\n"
    "  calibration.points: 24\n"
    "  calibration.settle_s: 0.5\n"
    "product:\n"
    "  controller.preset: [recommended, paper]\n"
    "random:\n"
    "  count: 2\n"
    "  seed: 5\n"
    "  keys:\n"
    "    model_overrides.flex_stiffness: {uniform: [1.45e6, 1.75e6]}\n";

// Four cases, two cranes: each shard owns whole cranes and calibrates each once; the whole sweep
// run against one shard's calibrations reads that crane's back and gives the same rows.
TEST(SelfCalibration, EachCraneIsCalibratedOnceInTheShardThatRunsIt) {
  const std::string d = Dir("self_calibration_shards");
  const auto sweep =
      LoadSweep(Write(d, "s.yaml", "base: " + ScenarioDir() + "/lab-path/compensated.yaml\n" + kTwoCranes));
  ASSERT_EQ(sweep.cases.size(), 4u);
  std::map<std::string, std::string> crane_of;  // case -> calibration id
  std::map<std::string, double> reduction;
  std::set<std::string> ids;
  for (int s = 1; s <= 2; ++s) {
    BatchOptions o;
    o.out_dir = d + "/shard-" + std::to_string(s);
    o.shard = {s, 2};
    const auto r = RunBatch(sweep, o);
    const auto folders = Folders(o.out_dir + "/calibrations");
    ASSERT_EQ(folders.size(), 1u) << "shard " << s << " calibrated " << folders.size() << " cranes";
    ASSERT_EQ(r.rows.size(), 2u);
    for (const auto& row : r.rows) {
      EXPECT_EQ(row["calibration"]["id"], folders[0]);
      EXPECT_FALSE(row["calibration"]["resumed"].get<bool>());
      crane_of[row["case"]] = folders[0];
      reduction[row["case"]] = row["reduction_pct"].get<double>();
    }
    ids.insert(folders[0]);
  }
  EXPECT_EQ(ids.size(), 2u);
  EXPECT_EQ(crane_of.size(), 4u);
  // Draw r is case r and case 2 + r (the draw fastest): the same crane under both presets.
  EXPECT_EQ(crane_of["case-0000"], crane_of["case-0002"]);
  EXPECT_NE(crane_of["case-0000"], crane_of["case-0001"]);

  const std::string shard_1_crane = Folders(d + "/shard-1/calibrations")[0];
  BatchOptions all;
  all.out_dir = d + "/all";
  all.calibrations = d + "/shard-1/calibrations";
  const auto r = RunBatch(sweep, all);
  ASSERT_EQ(r.rows.size(), 4u);
  int resumed = 0;
  for (const auto& row : r.rows) {
    const bool from_shard_1 = row["calibration"]["id"] == shard_1_crane;
    EXPECT_EQ(row["calibration"]["resumed"].get<bool>(), from_shard_1) << row["case"];
    resumed += from_shard_1;
    EXPECT_EQ(row["reduction_pct"].get<double>(), reduction.at(row["case"].get<std::string>())) << row["case"];
  }
  EXPECT_EQ(resumed, 2) << "shard 1's crane, under both presets";
  EXPECT_EQ(Folders(d + "/shard-1/calibrations").size(), 2u);  // the crane shard 1 had not calibrated, added
}

TEST(SelfCalibration, TheKeyIsTheCraneNotTheController) {
  scenario::Scenario a;
  a.calibration.campaign = "realistic";
  auto b = a;
  b.run.controller = controller::ControllerConfig::Paper();
  b.run.payload_kg = 300;
  b.run.to = {0.4, 0.6, 2.5};
  EXPECT_EQ(CalibrationKey(a), CalibrationKey(b));
  auto stiff = a;
  stiff.run.overrides.flex_stiffness = 1.7e6;
  auto biased = a;
  biased.run.sensors.pressure_bias.a[0] = 1e5;
  auto hot = a;
  hot.run.plugin_overrides["main"]["bulk_liquid"] = 1.2e9;
  auto fewer = a;
  fewer.calibration.points = 100;
  for (const auto* other : {&stiff, &biased, &hot, &fewer}) EXPECT_NE(CalibrationKey(a), CalibrationKey(*other));
}

// The realistic campaign on a crane: driven, its own transducers and noise seed, the block's schedule.
TEST(SelfCalibration, TheRealisticCampaignIsTheCranesOwn) {
  scenario::Calibration c;
  c.campaign = "realistic";
  c.points = 250, c.settle_s = 4, c.read_s = 2;
  scenario::RunSpec run;
  run.sensors.pressure_bias.b[1] = -1.5e5;
  run.sensors.position_noise = 2.5e-6;
  run.sensors.seed = 777;
  const CampaignOptions o = CampaignFor(c, run, 1);
  EXPECT_TRUE(o.drive);
  EXPECT_EQ(o.points, 250);
  EXPECT_EQ(o.drive_settle_s, 4.0);
  EXPECT_EQ(o.read_s, 2.0);
  EXPECT_EQ(o.sensors.pressure_bias.b[1], -1.5e5);
  EXPECT_EQ(o.sensors.position_noise, 2.5e-6);
  EXPECT_EQ(o.seed, 777u);
  EXPECT_FALSE(o.tracker.Ideal());
  EXPECT_EQ(o.payload_kg, 581.0);
  c.campaign = "noise-free";
  const CampaignOptions p = CampaignFor(c, run, 1);
  EXPECT_FALSE(p.Realistic());
  EXPECT_EQ(p.settle_s, 4.0);
}

// Only the simulated crane can be calibrated: the deployment (EstimatorFor) asks for weights; a
// campaign that is not one is an input error naming the file, line and key.
TEST(SelfCalibration, BadInputIsNamed) {
  const std::string d = Dir("self_calibration_input");
  const std::string base = "name: x\npath:\n  from: [0.395, 0.6151, 3.288]\ncontroller:\n  static_compensation: true\n";
  const auto sc = scenario::LoadScenario(Write(d, "a.yaml", base + "calibration:\n  campaign: realistic\n"));
  try {
    scenario::EstimatorFor(sc);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("calibration.campaign"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(scenario::EstimatorFor(sc, scenario::DefaultWeightsPath()));
  try {
    scenario::LoadScenario(Write(d, "b.yaml", base + "calibration:\n  campaign: lab\n"));
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("b.yaml:7: calibration.campaign: 'lab' is not a campaign"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace crane::studies
