// The laser-tracker campaign (studies/virtual_campaign.h): its defaults are today's
// campaign (the shipped data); the realistic one drives each pose with the
// position controller, reads noisy transducers and a noisy tracker, and is
// the same for a seed whatever the number of jobs.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <vector>

#include "controller/estimator/campaign_file.h"
#include "scenario/run_spec.h"
#include "sim/model.h"
#include "studies/virtual_campaign.h"

namespace crane::studies {
namespace {

std::string ShippedCampaign() {
  return (std::filesystem::path(scenario::DefaultWeightsPath()).parent_path() / "campaign_581kg.csv").string();
}

// A short driven campaign: the schedule shortened, the physics the same.
CampaignOptions ShortDrive(int points) {
  CampaignOptions o;
  o.points = points;
  o.drive = true;
  o.drive_settle_s = 3.0;
  o.load_ramp_s = 1.0;
  o.read_s = 0.5;
  return o;
}

TEST(Campaign, DefaultsAreTodaysCampaign) {
  const CampaignOptions o;
  EXPECT_FALSE(o.Realistic());
  EXPECT_EQ(o.first, 1);
  // The first 6 poses are the shipped campaign's first 12 rows (a Halton prefix).
  auto c = o;
  c.points = 6;
  c.jobs = 2;
  const auto fresh = RunCampaign(sim::DefaultModelPath(), c);
  const auto shipped = controller::ReadCampaign(ShippedCampaign());
  ASSERT_EQ(fresh.size(), 12u);
  for (size_t i = 0; i < fresh.size(); ++i) {
    const auto &a = fresh[i], &b = shipped[i];
    EXPECT_EQ(a.point, b.point);
    EXPECT_EQ(a.payload_kg, b.payload_kg);
    // The CSV keeps 9 decimals of a metre and 0.1 Pa: equal to its last digit.
    for (auto [x, y] :
         {std::pair{a.x_m, b.x_m}, {a.x_k, b.x_k}, {a.x_t, b.x_t}, {a.tip_x, b.tip_x}, {a.tip_z, b.tip_z}})
      EXPECT_NEAR(x, y, 1.5e-9) << "row " << i;
    EXPECT_NEAR(a.p_a_main, b.p_a_main, 0.1) << "row " << i;
    EXPECT_NEAR(a.p_b_main, b.p_b_main, 0.1) << "row " << i;
  }
}

TEST(Campaign, DrivenPoseIsReachedAndHeld) {
  auto o = ShortDrive(3);
  o.drive_settle_s = 10.0;  // the default hold: the structure's 3% damping needs it
  o.read_s = 1.0;
  o.jobs = 2;
  const auto poses = CampaignPoses(o);
  const auto rows = RunCampaign(sim::DefaultModelPath(), o);
  CampaignOptions placed;
  placed.points = 3;
  const auto exact = RunCampaign(sim::DefaultModelPath(), placed);
  ASSERT_EQ(rows.size(), 6u);
  for (int i = 0; i < 3; ++i) {
    // Driven from the previous pose (the first from the box's low corner):
    // the position loops end within their deadband compensation's reach
    // (transition main 0.07 mm, knuckle 0.05 mm; the telescope's loop hunts
    // by about a millimetre), with and without payload.
    for (int k = 0; k < 2; ++k) {
      const auto& r = rows[2 * i + k];
      EXPECT_EQ(r.point, i);
      EXPECT_NEAR(r.x_m, poses[i].x_m, 3e-4) << "pose " << i << " payload " << r.payload_kg;
      EXPECT_NEAR(r.x_k, poses[i].x_k, 3e-4) << "pose " << i << " payload " << r.payload_kg;
      EXPECT_NEAR(r.x_t, poses[i].x_t, 3e-3) << "pose " << i << " payload " << r.payload_kg;
    }
    // The measured deflection is the placed campaign's within 10% (the loops
    // give a little under the load: the driven one is larger).
    const double dz = rows[2 * i + 1].tip_z - rows[2 * i].tip_z, dz_exact = exact[2 * i + 1].tip_z - exact[2 * i].tip_z;
    EXPECT_LT(dz_exact, -0.03) << "pose " << i;
    EXPECT_NEAR(dz, dz_exact, 0.1 * std::abs(dz_exact)) << "pose " << i;
  }
}

TEST(Tracker, NoiseHasTheStatedStandardDeviation) {
  VirtualTracker t(kLaserTrackerClass, 42);
  const kinematics::TipPosition tip{7.0, 4.0};
  // 7.5 um + 3 um/m at sqrt(3^2 + 4^2 + 4^2) m from the station (4, -4, 0) m.
  const double sigma = 7.5e-6 + 3e-6 * std::sqrt(41.0);
  EXPECT_NEAR(t.Sigma(tip), sigma, 1e-15);
  const int n = 40000;
  double sx = 0, sz = 0, sxx = 0, szz = 0, sxz = 0;
  for (int i = 0; i < n; ++i) {
    const auto m = t.Measure(tip);
    const double ex = m.x - tip.x, ez = m.z - tip.z;
    sx += ex, sz += ez, sxx += ex * ex, szz += ez * ez, sxz += ex * ez;
  }
  // The sample deviation's standard error is sigma / sqrt(2n) = 0.35%:
  // 2.5% is seven of them; the mean's is sigma / sqrt(n), 5 of them allowed.
  EXPECT_NEAR(std::sqrt(sxx / n), sigma, 0.025 * sigma);
  EXPECT_NEAR(std::sqrt(szz / n), sigma, 0.025 * sigma);
  EXPECT_LT(std::abs(sx / n), 5 * sigma / std::sqrt(n));
  EXPECT_LT(std::abs(sz / n), 5 * sigma / std::sqrt(n));
  EXPECT_LT(std::abs(sxz / n) / (sigma * sigma), 5 / std::sqrt(n));  // x and z independent
  // The ideal tracker reads the exact tip.
  VirtualTracker ideal(TrackerSpec{}, 42);
  EXPECT_EQ(ideal.Measure(tip).x, tip.x);
  EXPECT_EQ(ideal.Measure(tip).z, tip.z);
}

TEST(Tracker, TheSeedFixesTheReadings) {
  VirtualTracker a(kLaserTrackerClass, 7), b(kLaserTrackerClass, 7), c(kLaserTrackerClass, 8);
  const kinematics::TipPosition tip{6.5, 2.0};
  int differ = 0;
  for (int i = 0; i < 100; ++i) {
    const auto ra = a.Measure(tip), rb = b.Measure(tip), rc = c.Measure(tip);
    EXPECT_EQ(ra.x, rb.x);
    EXPECT_EQ(ra.z, rb.z);
    differ += ra.x != rc.x;
  }
  EXPECT_EQ(differ, 100);
}

TEST(Campaign, RealisticIsTheSameForAnySplitOfThePoses) {
  auto o = ShortDrive(2);
  o.sensors.position_noise = 2.5e-6;
  o.sensors.position_resolution = 2e-6;
  o.sensors.pressure_noise = 4e4;
  o.sensors.delay = 0.002;
  o.tracker = kLaserTrackerClass;
  o.seed = 5;
  o.jobs = 1;
  const auto one = RunCampaign(sim::DefaultModelPath(), o);
  o.jobs = 2;
  const auto two = RunCampaign(sim::DefaultModelPath(), o);
  ASSERT_EQ(one.size(), two.size());
  for (size_t i = 0; i < one.size(); ++i) {
    EXPECT_EQ(one[i].x_m, two[i].x_m) << "row " << i;
    EXPECT_EQ(one[i].x_t, two[i].x_t) << "row " << i;
    EXPECT_EQ(one[i].tip_x, two[i].tip_x) << "row " << i;
    EXPECT_EQ(one[i].tip_z, two[i].tip_z) << "row " << i;
    EXPECT_EQ(one[i].p_a_main, two[i].p_a_main) << "row " << i;
  }
  // A pose's noise is keyed by its Halton index: the same readings in a
  // campaign that starts one pose later.
  o.first = 2;
  o.points = 1;
  const auto later = RunCampaign(sim::DefaultModelPath(), o);
  EXPECT_EQ(later[0].point, 0);
  EXPECT_EQ(later[0].tip_z, one[2].tip_z);
  EXPECT_EQ(later[1].x_m, one[3].x_m);
  // Another seed, other readings.
  o.seed = 6;
  const auto other = RunCampaign(sim::DefaultModelPath(), o);
  EXPECT_NE(other[0].tip_z, later[0].tip_z);
  EXPECT_NE(other[0].x_m, later[0].x_m);
}

TEST(Campaign, TheControllerClosesItsLoopOnTheBiasedSensor) {
  // A main position sensor reading 1 mm long: the controller holds the
  // reading at the pose, so the crane stands 1 mm of main cylinder short,
  // which the tracker sees as some 15 mm of tip (the lever of this crane).
  auto o = ShortDrive(1);
  const auto exact = RunCampaign(sim::DefaultModelPath(), o);
  o.sensors.position_bias = {1e-3, 0.0, 0.0};
  const auto biased = RunCampaign(sim::DefaultModelPath(), o);
  EXPECT_NEAR(biased[0].x_m, exact[0].x_m, 3e-4);  // the readings agree
  const double moved = std::hypot(biased[0].tip_x - exact[0].tip_x, biased[0].tip_z - exact[0].tip_z);
  EXPECT_GT(moved, 8e-3);
  EXPECT_LT(moved, 25e-3);
}

}  // namespace
}  // namespace crane::studies
