// What a scenario may ask of the deployment, and what is derived from it:
// the start tolerance and the tracking watchdog have maxima a file cannot
// exceed; durations derived from the path are checked where they are
// computed, naming the key; the path always starts where the crane is, at
// the scenario's speed (no step at start, a hold included); candump
// timestamps are integer microseconds.
#include <gtest/gtest.h>

#include <cmath>
#include <fmt/format.h>
#include <string>

#include "backends/can/codec.h"
#include "controller/kinematics/nominal.h"
#include "runtime/deploy.h"
#include "runtime/deploy_log.h"
#include "scenario/scenario.h"
#include "tests/test_files.h"

namespace crane {
namespace {

constexpr const char* kBase =
    "name: hold\n"
    "path:\n"
    "  from: [0.395, 0.6151, 4.168]\n";

std::string ErrorOf(const std::string& text, const std::string& name) {
  const std::string path = test::Write(test::Dir("deploy_config_" + name), "s.yaml", text);
  try {
    scenario::LoadScenario(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(DeployConfig, SafetyBoundsHaveMaxima) {
  struct Case {
    std::string text, expect;
  };
  const Case cases[] = {
      {"deploy:\n  start_tolerance: 0.3\n", ":5: deploy.start_tolerance: 0.3 is outside [0, 0.05] m"},
      {"deploy:\n  start_tolerance: 1.0\n", ":5: deploy.start_tolerance: 1 is outside [0, 0.05] m"},
      {"deploy:\n  tracking_error_limit: 1\n", ":5: deploy.tracking_error_limit: 1 is outside (0, 0.1] m"},
      {"deploy:\n  tracking_error_cycles: 100000\n",
       ":5: deploy.tracking_error_cycles: 100000 is outside [1, 100] cycles"},
      {"deploy:\n  tracking_error_cycles: 101\n", ":5: deploy.tracking_error_cycles: 101 is outside [1, 100] cycles"},
  };
  int n = 0;
  for (const auto& c : cases) {
    const std::string e = ErrorOf(std::string(kBase) + c.text, fmt::format("max{}", n++));
    EXPECT_NE(e.find("s.yaml" + c.expect), std::string::npos) << "expected '" << c.expect << "' in: " << e;
  }
  // The maxima themselves are allowed.
  const std::string path = test::Write(test::Dir("deploy_config_at_max"), "s.yaml",
                                       std::string(kBase) +
                                           "deploy:\n  start_tolerance: 0.05\n  tracking_error_limit: 0.1\n"
                                           "  tracking_error_cycles: 100\n");
  const auto sc = scenario::LoadScenario(path);
  EXPECT_EQ(sc.deploy.start_tolerance, scenario::DeploySafety::kMaxStartTolerance);
  EXPECT_EQ(sc.deploy.tracking_error_limit, scenario::DeploySafety::kMaxTrackingErrorLimit);
  EXPECT_EQ(sc.deploy.tracking_error_cycles, scenario::DeploySafety::kMaxTrackingErrorCycles);
}

// The CAN layer's plausible position ranges come from the deploy block, checked naming the key;
// the defaults are the nominal crane's end stops with the margin scenario.h states, and what a
// deploy configuration gives is what the CAN layer gets.
TEST(DeployConfig, PositionRangesAreReadCheckedAndHandedToTheCanLayer) {
  struct Case {
    std::string text, expect;
  };
  const Case cases[] = {
      {"deploy:\n  position_max: [0.78, 0.82]\n", ":5: deploy.position_max: expected a list of 3 numbers"},
      {"deploy:\n  position_max: [0.78, 0.82, 30]\n", ":5: deploy.position_max[2]: 30 is outside [0, 20] m"},
      {"deploy:\n  position_min: [0.04, -0.1, 0.98]\n", ":5: deploy.position_min[1]: -0.1 is outside [0, 20] m"},
      {"deploy:\n  position_min: [0.04, 0.9, 0.98]\n",
       ":5: deploy.position_min[1]: the knuckle range [0.9, 0.82] m is empty"},
      {"deploy:\n  position_min: [0.04, 0.07, 0.98]\n  position_max: [0.78, 0.82, 0.98]\n",
       ":6: deploy.position_max[2]: the telescope range [0.98, 0.98] m is empty"},
      {"deploy:\n  position_max: 0.5\n", ":5: deploy.position_max: expected a list of 3 numbers"},
  };
  int n = 0;
  for (const auto& c : cases) {
    const std::string e = ErrorOf(std::string(kBase) + c.text, fmt::format("range{}", n++));
    EXPECT_NE(e.find("s.yaml" + c.expect), std::string::npos) << "expected '" << c.expect << "' in: " << e;
  }
  const scenario::DeploySafety d;
  const kinematics::CylinderRange stops[2] = {controller::kMainCylinder, controller::kKnuckleCylinder};
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(d.position_min[i], stops[i].min_position - 0.02, 1e-12) << i;
    EXPECT_NEAR(d.position_max[i], stops[i].max_position + 0.02, 1e-12) << i;
  }
  double extended = controller::kTelescopeRetracted;
  for (const double h : controller::kTelescopeStrokes) extended += h;
  EXPECT_NEAR(d.position_min[2], controller::kTelescopeRetracted - 0.02, 1e-12);
  EXPECT_NEAR(d.position_max[2], extended + 0.025, 1e-12);

  const std::string path = test::Write(test::Dir("deploy_config_ranges"), "s.yaml",
                                       std::string(kBase) + "deploy:\n  position_min: [0.1, 0.2, 1.5]\n"
                                                            "  position_max: [0.5, 0.6, 4.5]\n");
  const auto safety = runtime::CanSafety(scenario::LoadScenario(path).deploy);
  const double lo[3] = {0.1, 0.2, 1.5}, hi[3] = {0.5, 0.6, 4.5};
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(safety.x_min[i], lo[i]) << i;
    EXPECT_EQ(safety.x_max[i], hi[i]) << i;
  }
}

TEST(DeployConfig, DerivedDurationsAreCheckedNamingTheirKey) {
  // speed_fraction 1e-300: a path of ~1e300 s (it overflowed lround in deploy before).
  std::string e = ErrorOf("name: far\npath:\n  from: [0.395, 0.6151, 4.168]\n  to: [0.4869, 0.6161, 2.015]\n"
                          "  speed_fraction: 1e-300\n",
                          "fraction");
  EXPECT_NE(e.find("s.yaml:5: path.speed_fraction: 1e-300 gives a path duration of"), std::string::npos) << e;
  EXPECT_NE(e.find("more than 36000 s"), std::string::npos) << e;
  // The run's duration derived from path.start + path.duration + 20 s.
  e = ErrorOf("name: late\npath:\n  from: [0.395, 0.6151, 4.168]\n  start: 35990\n", "late");
  EXPECT_NE(
      e.find("s.yaml:1: duration: not given, and path.start + path.duration + 20 s is 36010 s, more than 36000 s"),
      std::string::npos)
      << e;
  // The path from the measured pose derives its own duration: checked too (it throws, deploy refuses: exit 2).
  scenario::RunSpec run;
  run.from = run.to = {0.395, 0.6151, 4.168};
  run.speed_fraction = 1e-9;
  try {
    scenario::PathFromMeasured(run, {0.40, 0.6151, 4.168});
    ADD_FAILURE() << "a path of about 3e8 s was planned";
  } catch (const InputError& x) {
    EXPECT_NE(std::string(x.what()).find("path.speed_fraction: 1e-09 gives the path from the measured pose"),
              std::string::npos)
        << x.what();
  }
}

// The path from a measured pose off the scenario's start: it starts there, still, and no
// cylinder is asked to go faster than the speed fraction allows, a hold (from == to) included.
void ExpectSmoothStart(const scenario::RunSpec& run, const controller::Vec3& measured) {
  const auto path = scenario::PathFromMeasured(run, measured);
  const controller::ControllerConfig c;
  double worst_speed = 0, worst_step = 0;
  controller::Vec3 previous = measured;
  for (double t = 0; t <= path.end() + 0.5; t += 0.01) {
    const auto s = path.Sample(t);
    for (int i = 0; i < 3; ++i) {
      const double v_max = 1.0 / (s.velocity[i] >= 0 ? c.kff_out[i] : c.kff_in[i]);
      worst_speed = std::max(worst_speed, std::abs(s.velocity[i]) / v_max);
      worst_step = std::max(worst_step, std::abs(s.position[i] - previous[i]) / (0.01 * v_max));
      previous[i] = s.position[i];
    }
  }
  const auto first = path.Sample(0.0);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(first.position[i], measured[i]);
  EXPECT_EQ(first.velocity, (controller::Vec3{0, 0, 0}));
  EXPECT_LE(worst_speed, run.speed_fraction * (1 + 1e-9)) << "peak velocity over 1/k_ff";
  EXPECT_LE(worst_step, run.speed_fraction * (1 + 1e-9)) << "largest move in one cycle over 1/k_ff's";
  std::printf("[ figures  ] path from %.1f mm off: %.2f s, peak velocity %.3f of 1/k_ff\n",
              1e3 * std::abs(measured[0] - run.from.x_m), path.end() - path.start(), worst_speed);
}

TEST(DeployConfig, ThePathStartsStillAtTheMeasuredPoseAtItsOwnSpeed) {
  scenario::RunSpec hold;
  hold.from = hold.to = {0.395, 0.6151, 4.168};
  hold.path_duration = scenario::PathDuration(hold.from, hold.to);  // what the loader derives: the 1 ms floor
  ASSERT_EQ(hold.path_duration, 1e-3);
  ExpectSmoothStart(hold, {0.395 + 0.009, 0.6151, 4.168});  // 9 mm off: it was a 1 ms step (u 0 -> 0.34)
  ExpectSmoothStart(hold, {0.395 + scenario::DeploySafety::kMaxStartTolerance, 0.6151, 4.168});
  ExpectSmoothStart(hold, {0.395 - scenario::DeploySafety::kMaxStartTolerance, 0.6151 + 0.05, 4.168 - 0.05});
  // A path with an explicit, short duration: the measured offset cannot make it faster either.
  scenario::RunSpec moving = hold;
  moving.to = {0.4869, 0.6161, 2.015};
  moving.path_duration = scenario::PathDuration(moving.from, moving.to);
  ExpectSmoothStart(moving, {0.395 + 0.05, 0.6151, 4.168});
  // At the scenario's own start nothing changes: the scenario's duration.
  const auto exact = scenario::PathFromMeasured(moving, {0.395, 0.6151, 4.168});
  EXPECT_EQ(exact.end() - exact.start(), moving.path_duration);
}

TEST(DeployConfig, CandumpTimestampsAreIntegerMicroseconds) {
  int64_t us = 0;
  std::string iface, why;
  can::Frame f;
  // 12 integer digits: a double resolves ~1e-4 s there; the integer keeps every microsecond.
  ASSERT_TRUE(can::ParseCandumpLine("(999999999000.010001) can0 0CFF1013#0000000000000000", us, iface, f, why)) << why;
  EXPECT_EQ(us, 999999999000010001LL);
  ASSERT_TRUE(can::ParseCandumpLine("(999999999999.999999) can0 7FF#", us, iface, f, why)) << why;
  EXPECT_EQ(us, 999999999999999999LL);
  ASSERT_TRUE(can::ParseCandumpLine("(1.5) can0 7FF#", us, iface, f, why)) << why;
  EXPECT_EQ(us, 1500000);
  ASSERT_TRUE(can::ParseCandumpLine("(1.000000000) can0 7FF#", us, iface, f, why)) << why;
  EXPECT_EQ(us, 1000000);
  EXPECT_FALSE(can::ParseCandumpLine("(1.0000001) can0 7FF#", us, iface, f, why));
  EXPECT_NE(why.find("finer than a microsecond"), std::string::npos) << why;
  EXPECT_FALSE(can::ParseCandumpLine("(1000000000000.0) can0 7FF#", us, iface, f, why)) << "13 integer digits";
}

TEST(DeployConfig, LogHeaderReadsBackAndRefusesOthers) {
  runtime::LogMode m{true, 0.5, 0.01, 3}, back;
  std::string why;
  const std::string line = runtime::LogHeaderLine(m);
  EXPECT_EQ(line, "# crane deploy: mode sync, sync_timeout_s 0.5, period_s 0.01, max_missed_cycles 3");
  ASSERT_TRUE(runtime::ParseLogHeader(line, back, why)) << why;
  EXPECT_TRUE(back.sync);
  EXPECT_EQ(back.sync_timeout_s, 0.5);
  for (const char* bad : {"# crane deploy: mode fast, sync_timeout_s 5, period_s 0.01, max_missed_cycles 3",
                          "# crane deploy: mode sync, sync_timeout_s 1e9, period_s 0.01, max_missed_cycles 3",
                          "# crane deploy: mode sync, sync_timeout_s 5, period_s 0.02, max_missed_cycles 3",
                          "# crane deploy: mode sync, sync_timeout_s 5, period_s 0.01, max_missed_cycles 2.5",
                          "# crane deploy: mode sync, sync_timeout_s 5, period_s 0.01",
                          "# crane deploy: mode sync,,,"}) {
    EXPECT_FALSE(runtime::ParseLogHeader(bad, back, why)) << bad;
  }
}

}  // namespace
}  // namespace crane
