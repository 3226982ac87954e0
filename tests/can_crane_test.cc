// The controller's CAN backend against a fake crane ECU (tests/can_bus_fixture.h): sensors in and
// commands out, a silent crane, the deploy configuration's strokes, the bound on one cycle's
// traffic, and the transports' specs. Its faults on bad traffic: tests/can_faults_test.cc.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "backends/can/can_crane.h"
#include "backends/can/transport.h"
#include "tests/can_bus_fixture.h"
#include "tests/can_safety.h"
#include "tests/test_files.h"

namespace crane::can {
namespace {

using controller::IoStatus;

TEST_F(Bus, SensorsInCommandsOut) {
  EcuSends(0.42, 133e5);
  EXPECT_EQ(Cycle(0, 0.5), IoStatus::kOk) << crane_->fault();
  EXPECT_NEAR(state_.position[0], 0.42, 2e-5);
  EXPECT_NEAR(state_.p_a[0], 133e5, 0.1e5);
  EXPECT_NEAR(state_.p_b[2], 22e5, 0.01e5);
  const Signals s = EcuReceives();
  EXPECT_NEAR(s.valve[0], 0.5, 1e-4);
  EXPECT_NEAR(s.valve[1], -0.5, 1e-4);
  EXPECT_EQ(s.controller, Controller::kRunning);
}

TEST_F(Bus, SilentCraneGoesNeutralWithinOneCycleAndStaysLatched) {
  for (int k = 0; k < 5; ++k) {
    EcuSends();
    ASSERT_EQ(Cycle(k), IoStatus::kOk) << crane_->fault();
    EcuReceives();
  }
  // The crane falls silent: cycles 5, 6, 7 are within the allowance, 8 is not.
  int faulted_at = -1;
  for (int k = 5; k < 12 && faulted_at < 0; ++k) {
    if (Cycle(k) == IoStatus::kFault) faulted_at = k;
    const Signals s = EcuReceives();
    if (faulted_at >= 0) {
      EXPECT_EQ(s.valve[0], 0.0) << "neutral in the same cycle the fault is seen";
      EXPECT_EQ(s.controller, Controller::kFault);
    }
  }
  EXPECT_EQ(faulted_at, 8);
  EXPECT_NE(crane_->fault().find("no sensor frame for more than 3 cycles"), std::string::npos) << crane_->fault();
  // Latched: frames resume, commands stay neutral until an explicit reset.
  EcuSends();
  EXPECT_EQ(Cycle(12), IoStatus::kFault);
  EXPECT_EQ(EcuReceives().valve[0], 0.0);
  Rearm();
  EcuSends();
  EXPECT_EQ(Cycle(13), IoStatus::kOk) << crane_->fault();
  EXPECT_NEAR(EcuReceives().valve[0], 0.5, 1e-4);
}

// The plausible ranges are the deploy configuration's (a scenario's deploy block, through
// runtime::CanSafety), not the CAN layer's: a shorter main stroke there faults a reading the
// default accepts, a longer one accepts a reading the default faults.
TEST_F(Bus, TheDeployConfigurationsStrokesAreWhatTheSafetyCheckAccepts) {
  const std::string dir = test::Dir("can_crane_ranges");
  auto with_main_max = [&](double max) {
    const std::string yaml = fmt::format("name: ranges\npath:\n  from: [0.395, 0.6151, 4.168]\n"
                                         "deploy:\n  position_max: [{}, 0.82, 8.96]\n", max);
    const auto sc = scenario::LoadScenario(test::Write(dir, fmt::format("max{}.yaml", max), yaml));
    EXPECT_EQ(sc.deploy.position_max[0], max);
    crane_ = std::make_unique<CanCrane>(*controller_side_, 0.01, runtime::CanSafety(sc.deploy));
    ecu_decoder_.Resync();  // a new controller: its counters start afresh
    Arm();
  };
  int k = 0;
  Steady(k);  // the default configuration: the main cylinder at 0.4 m is plausible
  EcuSends(1.2);
  EXPECT_EQ(Cycle(k++), IoStatus::kFault) << "the default's main range ends at 0.78 m";
  EcuReceives();

  with_main_max(0.35);
  EcuSends(0.4);
  EXPECT_EQ(Cycle(k++), IoStatus::kFault);
  EXPECT_NE(crane_->fault().find("cylinder 0 at 0.4000 m is outside its plausible range [0.04, 0.35] m"),
            std::string::npos) << crane_->fault();
  EcuReceives();

  with_main_max(1.3);
  EcuSends(1.2);
  EXPECT_EQ(Cycle(k++), IoStatus::kOk) << crane_->fault();
  EcuReceives();

  // An empty range is refused where the CAN layer is made, naming the keys that give it.
  can::SafetyConfig empty = test::DefaultCanSafety();
  empty.x_max[2] = empty.x_min[2];
  try {
    CanCrane c(*controller_side_, 0.01, empty);
    ADD_FAILURE() << "an empty range was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("cylinder 2's plausible range [0.98, 0.98] m is empty"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("deploy.position_max"), std::string::npos) << e.what();
  }
}

// A bus that never runs dry (a babbling node, a loop on the link): Read
// stops after its bound and faults, instead of draining forever.
TEST(CanCraneBound, EndlessTrafficIsBoundedAndFaults) {
  struct Endless : Transport {
    long given = 0;
    std::string n = "endless";
    void Send(const Frame&) override {}
    bool Receive(Frame& f, double) override {
      f = Frame{};
      f.id = 0x18FEF100;  // not ours: no fault by itself
      f.len = 8;
      ++given;
      return true;
    }
    const std::string& name() const override { return n; }
  } bus;
  CanCrane crane(bus, test::DefaultCanOptions());
  crane.Configure(0.0);
  controller::CraneState st;
  EXPECT_EQ(crane.Read(0.0, 0.01, st), IoStatus::kFault);
  EXPECT_EQ(bus.given, CanCrane::kMaxFramesPerRead + 1);
  EXPECT_NE(crane.fault().find("more than 1000 frames in one cycle"), std::string::npos) << crane.fault();
}

TEST(Transport, BadSpecsAndMissingCanAreClearErrors) {
  EXPECT_THROW(OpenTransport("udp:1:x"), InputError);
  for (const char* bad : {"udp:99999999999999999999:1", "udp:1:2:3", "udp:+1:2", "udp: 1:2", "udp:1:-2", "udp:65536:1",
                          "udp:0:1", "udp::1", "udp:1:", "udp:1"}) {
    EXPECT_THROW(OpenTransport(bad), InputError) << bad;
  }
  EXPECT_THROW(OpenTransport(""), InputError);
  // An interface no machine has: the error path on every kernel (with CAN: "no such CAN interface";
  // without: "cannot open a SocketCAN socket ... this kernel has no CAN"), so the test neither skips
  // nor depends on whether a vcan0 exists.
  try {
    OpenTransport("nocrane7");
    ADD_FAILURE() << "opened a CAN interface named nocrane7";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("nocrane7"), std::string::npos) << what;
    EXPECT_TRUE(what.find("no such CAN interface") != std::string::npos ||
                what.find("SocketCAN socket") != std::string::npos)
        << what;
    std::printf("[ figures  ] SocketCAN here: %s\n", what.c_str());
  }
}

}  // namespace
}  // namespace crane::can
