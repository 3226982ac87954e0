// The crane interface's lifecycle (controller/io/crane_io.h): the state after
// every transition, every illegal transition refused without reaching the
// backend, and the neutral command outside `active`; on a recording backend
// and on the two real ones (the simulated crane, the CAN backend).
#include <gtest/gtest.h>

#include <ostream>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "backends/can/can_crane.h"
#include "tests/can_safety.h"
#include "backends/can/transport.h"
#include "controller/io/crane_io.h"
#include "scenario/scenario.h"
#include "sim/model.h"
#include "sim/plant.h"
#include "sim/sim_crane.h"

namespace crane::controller {

// Readable failures: the state's and the status's names, not their bytes.
void PrintTo(Lifecycle l, std::ostream* os) { *os << ToString(l); }
void PrintTo(IoStatus s, std::ostream* os) {
  static const char* names[] = {"kOk", "kNoData", "kFault", "kClosed"};
  *os << names[static_cast<int>(s)];
}

namespace {

using L = Lifecycle;

// Records every hook the base class lets through; each hook's result is settable.
class Recorder : public CraneInterface {
 public:
  IoStatus configure = IoStatus::kOk, activate = IoStatus::kOk, read = IoStatus::kOk, write = IoStatus::kOk;
  int configures = 0, activates = 0, resets = 0, reads = 0;
  std::vector<double> written;  // u[0] of every command the backend was handed

 protected:
  IoStatus OnConfigure(double) override { return ++configures, configure; }
  IoStatus OnActivate(double) override { return ++activates, activate; }
  void OnReset() override { ++resets; }
  IoStatus DoRead(double, double, CraneState&) override { return ++reads, read; }
  IoStatus DoWrite(double, double, const ValveCommand& c) override {
    written.push_back(c.u[0]);
    return write;
  }
};

ValveCommand Open(double u) { return ValveCommand{{u, u, u}}; }

TEST(Lifecycle, EveryLegalTransitionAndItsState) {
  Recorder io;
  CraneState st;
  EXPECT_EQ(io.lifecycle(), L::kUnconfigured);
  EXPECT_EQ(io.Configure(0.0), IoStatus::kOk);
  EXPECT_EQ(io.lifecycle(), L::kInactive);
  EXPECT_EQ(io.Read(0.0, 0.01, st), IoStatus::kOk) << "a controller may look before it drives";
  EXPECT_EQ(io.Write(0.0, 0.01, Open(0.5)), IoStatus::kOk);
  EXPECT_EQ(io.Activate(0.01), IoStatus::kOk);
  EXPECT_EQ(io.lifecycle(), L::kActive);
  EXPECT_EQ(io.Write(0.01, 0.01, Open(0.5)), IoStatus::kOk);
  EXPECT_EQ(io.Deactivate(0.02), IoStatus::kOk);
  EXPECT_EQ(io.lifecycle(), L::kInactive);
  EXPECT_EQ(io.Activate(0.03), IoStatus::kOk);
  EXPECT_EQ(io.lifecycle(), L::kActive);
  EXPECT_EQ(io.Shutdown(0.04), IoStatus::kOk);
  EXPECT_EQ(io.lifecycle(), L::kFinalized);
  io.Reset();
  EXPECT_EQ(io.lifecycle(), L::kUnconfigured);
  EXPECT_EQ(io.Configure(0.05), IoStatus::kOk);
  EXPECT_EQ(io.lifecycle(), L::kInactive);
  // Only the active Write passed the command on; inactive, Deactivate and Shutdown sent neutral.
  EXPECT_EQ(io.written, (std::vector<double>{0.0, 0.5, 0.0, 0.0}));
  EXPECT_EQ(io.configures, 2);
  EXPECT_EQ(io.activates, 2);
  EXPECT_EQ(io.resets, 1);
  EXPECT_EQ(io.reads, 1);
  EXPECT_STREQ(ToString(io.lifecycle()), "inactive");
}

TEST(Lifecycle, IllegalTransitionsAreRefusedAndNeverReachTheBackend) {
  Recorder io;
  CraneState st;
  // Unconfigured: nothing but Configure (and Shutdown, Reset).
  EXPECT_EQ(io.Activate(0.0), IoStatus::kClosed);
  EXPECT_EQ(io.Deactivate(0.0), IoStatus::kClosed);
  EXPECT_EQ(io.Read(0.0, 0.01, st), IoStatus::kClosed);
  EXPECT_EQ(io.Write(0.0, 0.01, Open(0.5)), IoStatus::kClosed);
  EXPECT_EQ(io.lifecycle(), L::kUnconfigured);
  EXPECT_EQ(io.activates + io.reads, 0);
  EXPECT_TRUE(io.written.empty());
  // Inactive: no second Configure, no Deactivate.
  ASSERT_EQ(io.Configure(0.0), IoStatus::kOk);
  EXPECT_EQ(io.Configure(0.0), IoStatus::kClosed);
  EXPECT_EQ(io.Deactivate(0.0), IoStatus::kClosed);
  EXPECT_EQ(io.lifecycle(), L::kInactive);
  EXPECT_EQ(io.configures, 1);
  EXPECT_TRUE(io.written.empty()) << "a refused Deactivate sends nothing";
  // Active: no Configure or second Activate.
  ASSERT_EQ(io.Activate(0.0), IoStatus::kOk);
  EXPECT_EQ(io.Configure(0.0), IoStatus::kClosed);
  EXPECT_EQ(io.Activate(0.0), IoStatus::kClosed);
  EXPECT_EQ(io.lifecycle(), L::kActive);
  EXPECT_EQ(io.configures, 1);
  EXPECT_EQ(io.activates, 1);
  // Finalized: nothing drives again without Reset; a Write hands the backend neutral.
  ASSERT_EQ(io.Shutdown(0.0), IoStatus::kOk);
  const size_t sent = io.written.size();
  EXPECT_EQ(io.Configure(0.0), IoStatus::kClosed);
  EXPECT_EQ(io.Activate(0.0), IoStatus::kClosed);
  EXPECT_EQ(io.Deactivate(0.0), IoStatus::kClosed);
  EXPECT_EQ(io.Read(0.0, 0.01, st), IoStatus::kClosed);
  EXPECT_EQ(io.Shutdown(0.0), IoStatus::kClosed);
  io.Write(0.0, 0.01, Open(0.7));
  EXPECT_EQ(io.lifecycle(), L::kFinalized);
  EXPECT_EQ(io.configures + io.activates + io.reads, 2) << "no refused call reached the backend";
  ASSERT_EQ(io.written.size(), sent + 1);
  EXPECT_EQ(io.written.back(), 0.0);
  // Shut down before ever configured: finalized, nothing sent.
  Recorder never;
  EXPECT_EQ(never.Shutdown(0.0), IoStatus::kClosed);
  EXPECT_EQ(never.lifecycle(), L::kFinalized);
  EXPECT_TRUE(never.written.empty());
}

TEST(Lifecycle, AFaultLatchesUntilResetAndEveryCommandIsNeutral) {
  Recorder io;
  CraneState st;
  io.activate = IoStatus::kFault;  // a backend that fails without saying why
  ASSERT_EQ(io.Configure(0.0), IoStatus::kOk);
  EXPECT_EQ(io.Activate(1.0), IoStatus::kFault);
  EXPECT_EQ(io.lifecycle(), L::kError);
  EXPECT_TRUE(io.faulted());
  EXPECT_EQ(io.fault(), "t = 1.00 s: activate failed");
  io.Fail("a second reason", 2.0);
  EXPECT_EQ(io.fault(), "t = 1.00 s: activate failed") << "the first reason wins";
  // In error: every transition refused with kFault, reads never reach the backend, writes are neutral.
  EXPECT_EQ(io.Configure(2.0), IoStatus::kFault);
  EXPECT_EQ(io.Activate(2.0), IoStatus::kFault);
  EXPECT_EQ(io.Deactivate(2.0), IoStatus::kFault);
  EXPECT_EQ(io.Read(2.0, 0.01, st), IoStatus::kFault);
  EXPECT_EQ(io.Write(2.0, 0.01, Open(0.5)), IoStatus::kFault);
  EXPECT_EQ(io.Shutdown(2.0), IoStatus::kFault);
  EXPECT_EQ(io.lifecycle(), L::kError) << "Shutdown does not hide a fault";
  EXPECT_EQ(io.reads, 0);
  EXPECT_EQ(io.written, (std::vector<double>{0.0, 0.0}));
  // The operator's reset: unconfigured, the fault cleared; Configure and Activate to drive again.
  io.activate = IoStatus::kOk;
  io.Reset();
  EXPECT_EQ(io.lifecycle(), L::kUnconfigured);
  EXPECT_EQ(io.fault(), "");
  EXPECT_EQ(io.Write(3.0, 0.01, Open(0.5)), IoStatus::kClosed);
  ASSERT_EQ(io.Configure(3.0), IoStatus::kOk);
  ASSERT_EQ(io.Activate(3.0), IoStatus::kOk);
  EXPECT_EQ(io.lifecycle(), L::kActive);
  // A write that fails while active: error, and the neutral goes out in the same call.
  io.written.clear();
  io.write = IoStatus::kFault;
  EXPECT_EQ(io.Write(4.0, 0.01, Open(0.5)), IoStatus::kFault);
  EXPECT_EQ(io.lifecycle(), L::kError);
  EXPECT_EQ(io.written, (std::vector<double>{0.5, 0.0}));
  EXPECT_EQ(io.fault(), "t = 4.00 s: write failed");
  // A read that fails while inactive latches too.
  io.write = IoStatus::kOk;
  io.Reset();
  io.read = IoStatus::kFault;
  ASSERT_EQ(io.Configure(5.0), IoStatus::kOk);
  EXPECT_EQ(io.Read(5.0, 0.01, st), IoStatus::kFault);
  EXPECT_EQ(io.lifecycle(), L::kError);
  EXPECT_EQ(io.fault(), "t = 5.00 s: read failed");
}

// The simulated crane: a refused Read does not step the physics; the valves open only while active.
TEST(Lifecycle, SimulatedCraneStepsAndDrivesOnlyWhenAllowed) {
  const auto sc = scenario::LoadScenario(scenario::ScenarioDir() + "/lab-path/uncompensated.yaml");
  auto model = sim::LoadModel(sim::DefaultModelPath());
  auto data = sim::MakeData(model.get());
  const sim::CraneModel crane(model.get());
  sim::PreparePlant(model.get(), data.get(), crane, sc.run);
  sim::SimulatedCrane io(model.get(), data.get(), crane, sc.run);
  const int main = crane.actuators()[0];
  CraneState st;
  EXPECT_EQ(io.Read(0.05, 0.05, st), IoStatus::kClosed);
  EXPECT_EQ(io.Activate(0.0), IoStatus::kClosed);
  EXPECT_EQ(io.lifecycle(), L::kUnconfigured);
  EXPECT_EQ(io.time(), 0.0) << "a refused Read must not step the plant";
  ASSERT_EQ(io.Configure(0.0), IoStatus::kOk);
  ASSERT_EQ(io.Read(0.05, 0.05, st), IoStatus::kOk) << io.fault();
  EXPECT_NEAR(io.time(), 0.05, 1e-9);
  EXPECT_EQ(io.Write(0.05, 0.05, Open(0.5)), IoStatus::kOk);
  EXPECT_EQ(data->ctrl[main], 0.0) << "inactive: neutral";
  ASSERT_EQ(io.Activate(0.05), IoStatus::kOk);
  io.Write(0.05, 0.05, Open(0.5));
  EXPECT_EQ(data->ctrl[main], 0.5);
  EXPECT_EQ(io.Deactivate(0.05), IoStatus::kOk);
  EXPECT_EQ(io.lifecycle(), L::kInactive);
  EXPECT_EQ(data->ctrl[main], 0.0) << "Deactivate sends neutral";
  ASSERT_EQ(io.Activate(0.05), IoStatus::kOk);
  io.Write(0.05, 0.05, Open(-0.4));
  EXPECT_EQ(io.Shutdown(0.05), IoStatus::kOk);
  EXPECT_EQ(io.lifecycle(), L::kFinalized);
  EXPECT_EQ(data->ctrl[main], 0.0) << "Shutdown sends neutral";
  EXPECT_EQ(io.Read(0.1, 0.05, st), IoStatus::kClosed);
  EXPECT_NEAR(io.time(), 0.05, 1e-9) << "finalized: no more steps";
}

// The CAN backend: what goes on the bus in each state (valve frames and the heartbeat's state).
TEST(Lifecycle, CanCraneSendsNeutralAndItsStateOutsideActive) {
  struct Wire : can::Transport {
    std::vector<can::Frame> sent;
    std::string n = "wire";
    void Send(const can::Frame& f) override { sent.push_back(f); }
    bool Receive(can::Frame&, double) override { return false; }
    const std::string& name() const override { return n; }
  } bus;
  can::CanCrane io(bus, test::DefaultCanOptions());
  can::Decoder ecu;
  // One Write's frames as the ECU decodes them.
  auto cycle = [&](double u) {
    bus.sent.clear();
    io.Write(0.0, 0.01, Open(u));
    can::Signals s;
    for (const auto& f : bus.sent) EXPECT_EQ(ecu.Decode(f, s), can::Error::kNone);
    return std::make_pair(bus.sent.size(), s);
  };
  EXPECT_EQ(cycle(0.5).first, 0u) << "unconfigured: nothing on the bus";
  EXPECT_EQ(io.Activate(0.0), IoStatus::kClosed);
  ASSERT_EQ(io.Configure(0.0), IoStatus::kOk);
  auto [n, s] = cycle(0.5);
  EXPECT_EQ(n, 4u) << "three valve commands and the heartbeat";
  EXPECT_EQ(s.valve[0], 0.0);
  EXPECT_EQ(s.controller, can::Controller::kInit);
  ASSERT_EQ(io.Activate(0.0), IoStatus::kOk);
  std::tie(n, s) = cycle(0.5);
  EXPECT_NEAR(s.valve[0], 0.5, 1e-4);
  EXPECT_EQ(s.controller, can::Controller::kRunning);
  bus.sent.clear();
  ASSERT_EQ(io.Shutdown(0.0), IoStatus::kOk);
  can::Signals last;
  for (const auto& f : bus.sent) EXPECT_EQ(ecu.Decode(f, last), can::Error::kNone);
  EXPECT_EQ(last.valve[0], 0.0);
  EXPECT_EQ(last.controller, can::Controller::kStopping);
  EXPECT_EQ(io.Configure(0.0), IoStatus::kClosed);
  io.Reset();
  ASSERT_EQ(io.Configure(0.0), IoStatus::kOk);
  io.Fail("test fault", 0.0);
  std::tie(n, s) = cycle(0.5);
  EXPECT_EQ(s.valve[0], 0.0);
  EXPECT_EQ(s.controller, can::Controller::kFault);
  EXPECT_EQ(io.Activate(0.0), IoStatus::kFault);
}

}  // namespace
}  // namespace crane::controller
