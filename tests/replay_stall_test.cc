// crane replay's own stall check on synthetic real-time deploy logs whose
// answer is known: the controller's frames of a cycle are stamped when the
// cycle began (deploy_log.h), so a cycle that began 4 periods late is the
// pacer's stall, found by the replay in that cycle with deploy's message; 2
// periods late is an overrun, not a fault. The logs are written here frame by
// frame, so nothing depends on timing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <fmt/format.h>
#include <map>
#include <string>

#include "backends/can/codec.h"
#include "runtime/deploy_log.h"
#include "runtime/replay.h"
#include "scenario/scenario.h"
#include "tests/test_files.h"

namespace crane::runtime {
namespace {

// A real-time deploy log of `cycles` cycles at `time_scale`: the crane's set at the scenario's start pose
// stamped k periods, then the controller's frames stamped k periods plus late[k] [us of controller time],
// never before the previous cycle's (the cycles after a late one begin at once, as the pacer's do);
// from cycle `fault_at` on the heartbeat says Fault and the log ends there with `end`.
std::string StallLog(const std::string& name, int cycles, const std::map<int, int64_t>& late, double time_scale,
                     int fault_at, const std::string& end) {
  can::Encoder crane, controller;
  std::string text = LogHeaderLine({false, 5.0, 0.01, 3, time_scale}) + "\n";
  auto line = [&](int64_t us, const can::Frame& f) { text += can::CandumpLine(us * 1e-6, "udp", f) + "\n"; };
  int64_t began = 0;
  for (int k = 0; k < cycles; ++k) {
    const int64_t t = k * 10000;
    line(t, crane.Positions(0.395, 0.6151, 4.168));
    line(t, crane.PressuresMainKnuckle(130e5, 10e5, 116e5, 10e5));
    line(t, crane.PressuresTelescope(20e5, 22e5));
    line(t, crane.EcuStatus(can::Ecu::kReady, 0, static_cast<uint16_t>(k)));
    const auto it = late.find(k);
    began = std::max(began, t + (it == late.end() ? 0 : it->second));
    for (int v = 0; v < 3; ++v) line(began, controller.ValveCommand(v, 0.0));
    line(began, controller.Heartbeat(k >= fault_at ? can::Controller::kFault : can::Controller::kRunning,
                                     static_cast<uint16_t>(k)));
    if (k >= fault_at) break;
  }
  text += std::string(kLogEnd) + end + "\n";
  return test::Write(test::Dir("replay_stall_" + name), "run.log", text);
}

ReplayResult ReplayOf(const std::string& log) {
  const auto sc = scenario::LoadScenario(scenario::ScenarioDir() + "/lab-path/uncompensated.yaml");
  return Replay(log, sc, nullptr, log + ".csv");
}

TEST(ReplayStall, ACycleFourPeriodsLateIsTheStallFoundByTheReplay) {
  // Cycle 10 two periods late (an overrun), cycle 20 four: deploy's fault, message and cycle.
  const std::string why =
      "the control loop stalled: cycle 20 began 40 ms late (more than 3 cycles of 10 ms; 2 overruns so far)";
  const auto r =
      ReplayOf(StallLog("four", 30, {{10, 20000}, {20, 40000}}, 1.0, 20, "FAULT t = 0.20 s: " + why + "; 21 cycles"));
  EXPECT_EQ(r.fault, "t = 0.20 s: " + why);
  EXPECT_FALSE(r.fault_from_log) << "the replay found it itself";
  EXPECT_TRUE(r.same_end) << r.logged_end;
  EXPECT_EQ(r.cycles, 21);
  EXPECT_EQ(r.cut, "");
}

TEST(ReplayStall, ACycleTwoPeriodsLateIsNoFault) {
  const auto r = ReplayOf(StallLog("two", 30, {{10, 20000}, {20, 20000}}, 1.0, 1 << 30, "completed; 30 cycles"));
  EXPECT_EQ(r.fault, "");
  EXPECT_TRUE(r.same_end) << r.logged_end;
  EXPECT_EQ(r.cycles, 30);
}

// The bound is in periods of wall time: at 0.25x a period is 40 ms, and 4 periods are 40 ms of the log's
// (controller) time, 160 ms of wall time.
TEST(ReplayStall, TheBoundFollowsTheLoggedTimeScale) {
  const auto r = ReplayOf(StallLog("scaled", 30, {{12, 40000}}, 0.25, 12, "FAULT t = 0.12 s: ...; 13 cycles"));
  EXPECT_EQ(r.fault,
            "t = 0.12 s: the control loop stalled: cycle 12 began 160 ms late (more than 3 cycles of 40 ms; 1 overruns "
            "so far)");
  EXPECT_FALSE(r.fault_from_log);
  const auto just = ReplayOf(StallLog("scaled_in", 30, {{12, 30000}}, 0.25, 1 << 30, "completed; 30 cycles"));
  EXPECT_EQ(just.fault, "") << "3 periods late is within the bound";
}

// A header without time_scale (a log of before it) reads as 1x; a sync header has none (no pacer).
TEST(ReplayStall, AHeaderWithoutTimeScaleIsOneAndSyncHasNone) {
  LogMode m;
  std::string why;
  ASSERT_TRUE(
      ParseLogHeader("# crane deploy: mode realtime, sync_timeout_s 5, period_s 0.01, max_missed_cycles 3", m, why))
      << why;
  EXPECT_EQ(m.time_scale, 1.0);
  ASSERT_TRUE(ParseLogHeader(LogHeaderLine({false, 5.0, 0.01, 3, 0.3}), m, why)) << why;
  EXPECT_EQ(m.time_scale, 0.3);
  EXPECT_EQ(LogHeaderLine({true, 5.0, 0.01, 3, 0.3}),
            "# crane deploy: mode sync, sync_timeout_s 5, period_s 0.01, max_missed_cycles 3");
  EXPECT_FALSE(ParseLogHeader(
      "# crane deploy: mode realtime, sync_timeout_s 5, period_s 0.01, max_missed_cycles 3, time_scale 0", m, why));
  EXPECT_FALSE(ParseLogHeader(
      "# crane deploy: mode sync, sync_timeout_s 5, period_s 0.01, max_missed_cycles 3, time_scale 1", m, why));
}

}  // namespace
}  // namespace crane::runtime
