// Every wait of the deployment honours a stop signal: the start-up handshake,
// the synchronous mode's wait for a sensor set, the real-time pacer's sleep,
// and the logs' final flush. RunDeploy runs on a thread against a fake crane
// ECU over UDP on loopback; the test raises the stop flag (what the signal
// handler does) and the fake ECU times the neutral commands and the Stopping
// heartbeat. The bounds are generous (the waits are 8 s, 15 s and 1 s long);
// the measured latencies are printed. And the logs' writer: complete lines
// reach the file within its flush period, dropped records leave a marker.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <fmt/format.h>
#include <random>
#include <thread>

#include "backends/can/transport.h"
#include "runtime/async_log.h"
#include "runtime/deploy.h"
#include "tests/test_files.h"

namespace crane::runtime {
namespace {

double Now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

// The crane's side: answers as told, and records when the controller's Stopping heartbeat came.
struct FakeEcu {
  enum class Answer { kNothing, kSync, kEveryHeartbeat, kNotReady };
  Answer answer = Answer::kNothing;
  int silent_after = 1 << 30;            // sync: no set after this cycle
  std::atomic<double> stopping_at{0.0};  // [s, steady clock]
  std::atomic<double> silent_since{0.0}, first_running{0.0};
  std::atomic<bool> neutral_before_stop{false}, done{false};
  std::unique_ptr<can::Transport> bus;
  can::Encoder enc;

  void Set(uint16_t cycle, can::Ecu state = can::Ecu::kReady) {
    bus->Send(enc.Positions(0.395, 0.6151, 4.168));
    bus->Send(enc.PressuresMainKnuckle(130e5, 10e5, 116e5, 10e5));
    bus->Send(enc.PressuresTelescope(20e5, 22e5));
    bus->Send(enc.EcuStatus(state, 0, cycle));
  }
  void Run() {
    can::Decoder dec;
    can::Signals s;
    int answered = -1;
    double valves = 0;
    while (!done) {
      can::Frame f;
      if (!bus->Receive(f, 0.01) || dec.Decode(f, s) != can::Error::kNone) continue;
      if (f.id != can::kHeartbeat) {
        valves += std::abs(s.valve[0]) + std::abs(s.valve[1]) + std::abs(s.valve[2]);
        continue;
      }
      if (s.controller == can::Controller::kStopping && stopping_at == 0.0) {
        stopping_at = Now();
        neutral_before_stop = valves == 0.0;
      }
      if (s.controller == can::Controller::kRunning && first_running == 0.0) first_running = Now();
      valves = 0;
      const int cycle = s.controller_cycle;
      if (answer == Answer::kEveryHeartbeat && s.controller != can::Controller::kStopping)
        Set(static_cast<uint16_t>(cycle));
      if (answer == Answer::kNotReady && s.controller == can::Controller::kInit) Set(0, can::Ecu::kInit);
      if (answer == Answer::kSync) {
        // The handshake's Init of cycle 0 gets cycle 0's set; a Running heartbeat of cycle k the next one.
        const int next = s.controller == can::Controller::kInit ? cycle : cycle + 1;
        if (next > answered && next <= silent_after) {
          Set(static_cast<uint16_t>(next));
          answered = next;
        } else if (next > silent_after && silent_since == 0.0) {
          silent_since = Now();
        }
      }
    }
  }
};

class Waits : public ::testing::Test {
 protected:
  void SetUp() override {
    std::mt19937 rng(static_cast<unsigned>(getpid()) ^ 0x5eed);
    for (int attempt = 0; attempt < 50 && !ecu_.bus; ++attempt) {
      port_ = 32000 + 2 * static_cast<int>(rng() % 10000);
      try {
        ecu_.bus = can::OpenTransport(fmt::format("udp:{}:{}", port_ + 1, port_));
      } catch (const InputError&) {  // a port another test holds
      }
    }
    ASSERT_TRUE(ecu_.bus) << "no free loopback port";
    d_.can = fmt::format("udp:{}:{}", port_, port_ + 1);
    d_.scenario = scenario::LoadScenario(scenario::ScenarioDir() + "/lab-path/uncompensated.yaml");
    d_.stop = &stop_;
    d_.signals = &signals_;
  }
  // Runs the deployment, raises the stop flag when `when` says so, and returns the time from
  // the flag to the Stopping heartbeat at the ECU [s].
  double StopWhen(const std::function<bool()>& when, DeployResult& r) {
    std::thread ecu([this] { ecu_.Run(); });
    std::thread deploy([&] { r = RunDeploy(d_); });
    const double start = Now();
    while (!when() && Now() - start < 20) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    const double raised = Now();
    stop_ = SIGINT;
    ++signals_;
    deploy.join();
    const double joined = Now();
    while (ecu_.stopping_at == 0.0 && Now() - joined < 1.0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    ecu_.done = true;
    ecu.join();
    EXPECT_GT(ecu_.stopping_at.load(), 0.0) << "no Stopping heartbeat";
    EXPECT_TRUE(ecu_.neutral_before_stop.load()) << "the valve commands before the Stopping heartbeat were not neutral";
    EXPECT_EQ(r.stopped_by, "SIGINT");
    EXPECT_EQ(r.fault, "");
    return ecu_.stopping_at - raised;
  }
  int port_ = 0;
  FakeEcu ecu_;
  DeployOptions d_;
  std::atomic<int> stop_{0}, signals_{0};
};

TEST_F(Waits, TheHandshakeEndsAtASignal) {
  d_.connect_timeout_s = 8.0;
  const double start = Now();
  DeployResult r;
  const double latency = StopWhen([&] { return Now() - start > 1.0; }, r);
  EXPECT_EQ(r.cycles, 0);
  EXPECT_LT(latency, 1.0) << "the handshake waits 8 s";
  std::printf("[ figures  ] handshake: signal to Stopping heartbeat %.1f ms\n", 1e3 * latency);
}

TEST_F(Waits, TheSyncWaitEndsAtASignal) {
  d_.sync = true;
  d_.sync_timeout_s = 15.0;
  d_.connect_timeout_s = 5.0;
  ecu_.answer = FakeEcu::Answer::kSync;
  ecu_.silent_after = 20;
  DeployResult r;
  const double latency = StopWhen([&] { return ecu_.silent_since > 0 && Now() - ecu_.silent_since > 0.3; }, r);
  EXPECT_EQ(r.cycles, 21) << "cycles 0-20 driven, the wait for 21 ended by the signal";
  EXPECT_DOUBLE_EQ(r.stop_time, 0.21);
  EXPECT_LT(latency, 1.0) << "the sync wait is 15 s";
  std::printf("[ figures  ] sync wait: signal to Stopping heartbeat %.1f ms\n", 1e3 * latency);
}

TEST_F(Waits, ThePacersSleepEndsAtASignal) {
  d_.time_scale = 0.01;  // a cycle every second of wall time
  d_.connect_timeout_s = 5.0;
  ecu_.answer = FakeEcu::Answer::kEveryHeartbeat;
  DeployResult r;
  const double latency = StopWhen([&] { return ecu_.first_running > 0 && Now() - ecu_.first_running > 0.2; }, r);
  EXPECT_EQ(r.cycles, 1);
  EXPECT_LT(latency, 0.5) << "the pacer sleeps 1 s";
  std::printf("[ figures  ] pacer sleep (1 s period): signal to Stopping heartbeat %.1f ms\n", 1e3 * latency);
}

// An ECU that answers but never says Ready: the handshake's failure counts the frames it heard.
TEST_F(Waits, TheHandshakesFailureCountsTheFramesHeard) {
  d_.connect_timeout_s = 0.5;
  ecu_.answer = FakeEcu::Answer::kNotReady;
  std::thread ecu([this] { ecu_.Run(); });
  const DeployResult r = RunDeploy(d_);
  ecu_.done = true;
  ecu.join();
  ASSERT_GE(r.frames_heard, 8) << r.fault;  // 4 a hello, a hello every 50 ms
  EXPECT_NE(r.fault.find(fmt::format("no crane ECU on {}: waited 0.5 s", d_.can)), std::string::npos) << r.fault;
  EXPECT_NE(
      r.fault.find(fmt::format("; {} frames heard, {} of them valid frames of ours", r.frames_heard, r.frames_heard)),
      std::string::npos)
      << r.fault;
}

TEST(AsyncLogWriter, CompleteLinesReachTheFileWithinItsFlushPeriod) {
  const std::string path = test::Dir("async_flush") + "/log.txt";
  io::KeptLog file(path);
  AsyncLog<int> log(&file, 100,
                    [](fmt::memory_buffer& b, const int& v) { fmt::format_to(std::back_inserter(b), "{}\n", v); });
  const double start = Now();
  double seen = -1;
  for (int i = 0; i < 50; ++i) log.Push(i);  // and then nothing: the writer must not wait for more
  while (Now() - start < 2.0 && seen < 0) {
    if (test::ReadAll(path + ".tmp").find("49\n") != std::string::npos) seen = Now() - start;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  EXPECT_GE(seen, 0) << "not in the file after 2 s";
  EXPECT_LT(seen, 1.0);
  std::printf("[ figures  ] 50 records on disk %.1f ms after they were pushed (flush period %.0f ms)\n", 1e3 * seen,
              1e3 * AsyncLog<int>::kFlushPeriod_s);
  log.Close();
}

TEST(AsyncLogWriter, DroppedRecordsLeaveAMarkerWhereTheyWereLost) {
  const std::string path = test::Dir("async_drop") + "/log.txt";
  io::KeptLog file(path);
  AsyncLog<int> log(&file, 8, [](fmt::memory_buffer& b, const int& v) {
    if (v == 0) std::this_thread::sleep_for(std::chrono::milliseconds(300));  // a stalled disk
    fmt::format_to(std::back_inserter(b), "{}\n", v);
  });
  for (int i = 0; i < 100; ++i) log.Push(i);
  log.Close();
  ASSERT_GT(log.dropped(), 0);
  ASSERT_EQ(file.Commit(), "");
  const std::string text = test::ReadAll(path);
  // Each marker stands where its records were lost: the next record is the one after them.
  long lines = 0, marked = 0, pending = 0, previous = -1;
  for (size_t at = 0; at < text.size();) {
    const size_t end = text.find('\n', at);
    ASSERT_NE(end, std::string::npos) << "a line without its end";
    const std::string line = text.substr(at, end - at);
    at = end + 1;
    if (line[0] == '#') {
      EXPECT_NE(line.find(" records dropped here: the log's ring was full"), std::string::npos) << line;
      pending += std::stol(line.substr(2));
      continue;
    }
    const long v = std::stol(line);
    EXPECT_EQ(v, previous + 1 + pending) << "record " << v << " after " << previous << " and a marker of " << pending;
    marked += pending;
    pending = 0;
    previous = v;
    ++lines;
  }
  marked += pending;
  EXPECT_EQ(previous + 1 + pending, 100) << "the last records' marker";
  EXPECT_EQ(marked, log.dropped());
  EXPECT_EQ(lines + marked, 100);
  std::printf("[ figures  ] ring of 8 behind a 300 ms stall: %ld of 100 records written, %ld marked dropped\n", lines,
              marked);
}

TEST(AsyncLogWriter, ASignalCutsTheFinalFlushShort) {
  const std::string path = test::Dir("async_cut") + "/log.txt";
  io::KeptLog file(path);
  AsyncLog<int> log(&file, 4000, [](fmt::memory_buffer& b, const int& v) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));  // 2000 records: 4 s to flush
    fmt::format_to(std::back_inserter(b), "{}\n", v);
  });
  for (int i = 0; i < 2000; ++i) log.Push(i);
  std::atomic<int> signals{0};
  std::thread signal([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    ++signals;
  });
  const double start = Now();
  log.Close([&] { return signals.load() > 0; });
  const double took = Now() - start;
  signal.join();
  EXPECT_LT(took, 2.0) << "the flush took its full 4 s";
  ASSERT_GT(log.not_written(), 0);
  ASSERT_EQ(file.Commit(), "");
  const std::string text = test::ReadAll(path);
  const long written = static_cast<long>(std::count(text.begin(), text.end(), '\n')) - 1;
  EXPECT_NE(text.find(fmt::format("# {} records not written: the flush was cut by a signal\n", log.not_written())),
            std::string::npos);
  EXPECT_EQ(written + log.not_written(), 2000);
  std::printf("[ figures  ] final flush cut %.0f ms after the signal (%ld of 2000 records written)\n",
              1e3 * (took - 0.2), written);
}

}  // namespace
}  // namespace crane::runtime
