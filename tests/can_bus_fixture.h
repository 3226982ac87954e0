// The CAN backend's tests' bus: a CanCrane on one end of a loopback UDP "bus" (this kernel has
// no CAN), a fake crane ECU on the other, configured and active with the default deploy
// configuration's checks.
#pragma once

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <fmt/format.h>

#include <memory>
#include <random>

#include "backends/can/can_crane.h"
#include "backends/can/transport.h"
#include "tests/can_safety.h"

namespace crane::can {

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
        port_ = port;
      } catch (const InputError&) {  // a port another test holds: cannot bind
        controller_side_.reset();
        ecu_side_.reset();
      }
    }
    ASSERT_TRUE(ecu_side_) << "no free loopback ports";
    crane_ = std::make_unique<CanCrane>(*controller_side_, test::DefaultCanOptions());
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
  // The ECU's frames for one cycle, its status stamped with the ECU's own cycle (one more per set, as a
  // real-time ECU keeping pace).
  void EcuSends(double xm = 0.4, double pa = 130e5) {
    ecu_side_->Send(ecu_.Positions(xm, 0.6, 3.0));
    ecu_side_->Send(ecu_.PressuresMainKnuckle(pa, 10e5, 116e5, 10e5));
    ecu_side_->Send(ecu_.PressuresTelescope(20e5, 22e5));
    ecu_side_->Send(ecu_.EcuStatus(Ecu::kReady, 0, ecu_cycle_++));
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
  // Raw bytes as one datagram to the controller's port (what no Frame can say: a short read).
  void SendRaw(const void* p, size_t n) {
    const int fd = socket(AF_INET, SOCK_DGRAM, 0);
    ASSERT_GE(fd, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    a.sin_port = htons(static_cast<uint16_t>(port_));
    EXPECT_EQ(sendto(fd, p, n, 0, reinterpret_cast<sockaddr*>(&a), sizeof a), static_cast<ssize_t>(n));
    close(fd);
  }
  static Frame ErrorFrame(uint32_t cls, int byte = 0, uint8_t detail = 0) {
    Frame f;
    f.kind = Kind::kError;
    f.id = cls;
    f.len = 8;
    f.data[byte] = detail;
    return f;
  }
  // Runs cycles with the ECU's frames until the crane is steady (a fresh start after Reset).
  void Steady(int& k) {
    EcuReceives();
    EcuSends();
    ASSERT_EQ(Cycle(k++), IoStatus::kOk) << crane_->fault();
    EcuReceives();
  }
  int port_ = 0;
  std::unique_ptr<Transport> controller_side_, ecu_side_;
  std::unique_ptr<CanCrane> crane_;
  Encoder ecu_;
  uint16_t ecu_cycle_ = 0;
  Decoder ecu_decoder_;
  controller::CraneState state_;
};

}  // namespace crane::can
