// The controller's CAN backend and its safety rules, against a fake crane
// ECU on the other end of a loopback UDP "bus" (this kernel has no CAN).
#include <gtest/gtest.h>
#include <unistd.h>

#include <fmt/format.h>

#include <random>

#include "backends/can/can_crane.h"
#include "backends/can/transport.h"

namespace crane::can {
namespace {

using controller::IoStatus;

class Bus : public ::testing::Test {
 protected:
  void SetUp() override {
    std::mt19937 rng(static_cast<unsigned>(getpid()));
    for (int attempt = 0; attempt < 50 && !ecu_side_; ++attempt) {  // ports another test may hold
      const int port = 30000 + 2 * static_cast<int>(rng() % 10000);
      try {
        controller_side_ = OpenTransport(fmt::format("udp:{}:{}", port, port + 1));
        ecu_side_ = OpenTransport(fmt::format("udp:{}:{}", port + 1, port));
      } catch (const TransportError&) {
        controller_side_.reset();
        ecu_side_.reset();
      }
    }
    ASSERT_TRUE(ecu_side_) << "no free loopback ports";
    crane_ = std::make_unique<CanCrane>(*controller_side_);
    Arm();
  }
  // Configured and active (no handshake in these tests: the fake ECU speaks when told).
  void Arm() {
    ASSERT_EQ(crane_->Configure(0.0), IoStatus::kOk) << crane_->fault();
    ASSERT_EQ(crane_->Activate(0.0), IoStatus::kOk) << crane_->fault();
  }
  // The operator's reset after a fault, then armed again.
  void Rearm() {
    crane_->Reset();
    Arm();
  }
  // The ECU's frames for one cycle.
  void EcuSends(double xm = 0.4, double pa = 130e5) {
    ecu_side_->Send(ecu_.Positions(xm, 0.6, 3.0));
    ecu_side_->Send(ecu_.PressuresMainKnuckle(pa, 10e5, 116e5, 10e5));
    ecu_side_->Send(ecu_.PressuresTelescope(20e5, 22e5));
    ecu_side_->Send(ecu_.EcuStatus(Ecu::kReady, 0));
  }
  // What the ECU receives after a controller write.
  Signals EcuReceives() {
    Signals s;
    Frame f;
    while (ecu_side_->Receive(f, 0.05)) {
      if (ecu_decoder_.Decode(f, s) != Error::kNone) ADD_FAILURE() << "the ECU rejected a controller frame";
      if (f.id == kHeartbeat) break;
    }
    return s;
  }
  IoStatus Cycle(int k, double u = 0.5) {
    controller::CraneState st;
    const IoStatus r = crane_->Read(k * 0.01, 0.01, st);
    state_ = st;
    controller::ValveCommand c;
    c.u = {u, -u, u};
    crane_->Write(k * 0.01, 0.01, c);
    return r;
  }
  std::unique_ptr<Transport> controller_side_, ecu_side_;
  std::unique_ptr<CanCrane> crane_;
  Encoder ecu_;
  Decoder ecu_decoder_;
  controller::CraneState state_;
};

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

TEST_F(Bus, GarbageFaultsAndImplausibleSensorsFault) {
  EcuSends();
  ASSERT_EQ(Cycle(0), IoStatus::kOk);
  EcuReceives();
  Frame junk = ecu_.Positions(0.4, 0.6, 3.0);
  junk.data[2] ^= 0x10;  // corrupted on the way
  ecu_side_->Send(junk);
  EXPECT_EQ(Cycle(1), IoStatus::kFault);
  EXPECT_NE(crane_->fault().find("checksum mismatch"), std::string::npos) << crane_->fault();
  EXPECT_EQ(EcuReceives().valve[0], 0.0);

  Rearm();
  EcuSends(1.2);  // the main cylinder reported 1.2 m: implausible
  EXPECT_EQ(Cycle(2), IoStatus::kFault);
  EXPECT_NE(crane_->fault().find("outside its plausible range"), std::string::npos) << crane_->fault();

  Rearm();
  EcuReceives();
  ecu_side_->Send(ecu_.EcuStatus(Ecu::kFault, 7));
  EcuSends();
  EXPECT_EQ(Cycle(3), IoStatus::kFault);
  EXPECT_NE(crane_->fault().find("ECU reports fault 7"), std::string::npos) << crane_->fault();
}

TEST(Transport, BadSpecsAndMissingCanAreClearErrors) {
  EXPECT_THROW(OpenTransport("udp:1:x"), TransportError);
  EXPECT_THROW(OpenTransport(""), TransportError);
  try {
    OpenTransport("vcan0");
    GTEST_SKIP() << "this kernel has CAN and a vcan0: the SocketCAN path opened";
  } catch (const TransportError& e) {
    EXPECT_NE(std::string(e.what()).find("vcan0"), std::string::npos) << e.what();
    std::printf("[ figures  ] SocketCAN here: %s\n", e.what());
  }
}

}  // namespace
}  // namespace crane::can
