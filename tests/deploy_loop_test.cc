// The deployment loop in one process: crane deploy's RunDeploy and the
// virtual ECU's RunEcuSim on two threads over UDP on loopback, in the
// synchronous mode (deterministic) and in real time. Checks that the cyclic
// loop allocates nothing on its thread (its logs go through preallocated
// rings to writer threads), that its logs are complete, and that a stall of
// the loop itself is said as a stall. The real-time runs go at a quarter of
// real time: the loop's bounds (3 cycles) are then 120 ms of wall time, which
// a busy machine's scheduling does not reach; the stall made here is 500 ms.
#include <gtest/gtest.h>
#include <pthread.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <ctime>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <fmt/format.h>
#include <fstream>
#include <new>
#include <random>
#include <thread>

#include "runtime/deploy.h"
#include "runtime/replay.h"
#include "ecu/ecu_sim.h"
#include "controller/estimator/estimator.h"
#include "studies/experiments.h"

#include "tests/alloc_counter.h"

namespace crane::runtime {
namespace {

long Lines(const std::string& path) {
  std::ifstream in(path);
  long n = 0;
  std::string line;
  while (std::getline(in, line)) ++n;
  return n;
}

// The pair on two threads; `sync` or real time at `time_scale`; `hook` is the deploy loop's. Counts heap
// allocations on the loop's thread between the hook's calls.
struct Pair {
  DeployResult deploy;
  ecu::EcuSimResult ecu;
  long in_loop = -1;
  std::string csv, candump;
  std::filesystem::path dir;  // the logs' folder, removed by the test
  scenario::Scenario scenario;  // what deploy ran (its replay runs the same)
  const controller::DeflectionEstimator* estimator = nullptr;
};
Pair RunPair(bool sync, double time_scale, double duration, const std::function<void(bool)>& hook = {},
             const std::function<void(DeployOptions&)>& tweak = {}) {
  static int run = 0;
  const auto dir = std::filesystem::temp_directory_path() / fmt::format("crane-loop-{}-{}", getpid(), ++run);
  std::filesystem::create_directories(dir);
  std::mt19937 rng(static_cast<unsigned>(getpid()) ^ static_cast<unsigned>(time(nullptr)));
  const int port = 40000 + 2 * static_cast<int>(rng() % 10000);

  scenario::Scenario sc = scenario::LoadScenario(scenario::ScenarioDir() + "/lab-path/compensated.yaml");
  sc.run.duration = duration;  // the path's first seconds: every block of the controller at work
  static const auto estimator = controller::DeflectionEstimator::Load(scenario::DefaultWeightsPath());

  Pair p;
  p.dir = dir;
  p.scenario = sc;
  p.estimator = &estimator;
  ecu::EcuSimOptions e;
  e.can = fmt::format("udp:{}:{}", port + 1, port);
  e.scenario = sc;
  e.sync = sync;
  e.time_scale = time_scale;
  e.wait_s = 30.0;
  std::thread ecu_thread([&] { p.ecu = ecu::RunEcuSim(e); });

  DeployOptions d;
  d.can = fmt::format("udp:{}:{}", port, port + 1);
  d.scenario = sc;
  d.estimator = &estimator;
  d.sync = sync;
  d.time_scale = time_scale;
  d.connect_timeout_s = 30.0;  // the ECU thread compiles its model first
  p.csv = d.csv = (dir / (sync ? "sync.csv" : "rt.csv")).string();
  p.candump = d.candump = (dir / (sync ? "sync.log" : "rt.log")).string();
  g_count_all_threads = false;  // only the loop's thread
  d.loop_hook = [&](bool entering) {
    if (entering) {
      g_allocations = 0;
      t_count_allocations = true;
    } else {
      t_count_allocations = false;
      p.in_loop = g_allocations.load();
    }
    if (hook) hook(entering);
  };
  if (tweak) tweak(d);
  p.deploy = RunDeploy(d);
  ecu_thread.join();
  return p;
}

TEST(DeployLoop, SyncModeAllocatesNothingInTheCycleAndLogsEveryCycle) {
  const Pair p = RunPair(true, 1.0, 6.0);
  const DeployResult& r = p.deploy;
  EXPECT_EQ(r.fault, "");
  EXPECT_EQ(r.cycles, 601);
  EXPECT_EQ(p.in_loop, 0) << "heap allocations in " << r.cycles << " cycles of the deploy loop";
  EXPECT_EQ(r.log_dropped, 0);
  EXPECT_EQ(ExitCode(r), 0);
  EXPECT_EQ(Lines(p.csv), 1 + 601 + 1);  // header, every cycle, the final neutral row
  // Per cycle 4 frames in and 4 out, plus the handshake's and the end's.
  EXPECT_GE(Lines(p.candump), 8 * 601);
  EXPECT_EQ(p.ecu.cycles, 601) << p.ecu.ended;
  std::printf("[ figures  ] %ld cycles, %ld allocations in the loop, %ld log lines\n", r.cycles, p.in_loop,
              Lines(p.candump));
  std::filesystem::remove_all(p.dir);
}

// The real-time path: the pacer's sleeps, the drain of whatever arrived, the staleness and ECU-pace checks.
TEST(DeployLoop, RealTimeAllocatesNothingInTheCycle) {
  const Pair p = RunPair(false, 0.25, 1.5);
  const DeployResult& r = p.deploy;
  ASSERT_EQ(r.fault, "") << "(a fault allocates its message: the count below would include it)";
  EXPECT_EQ(r.cycles, 151);
  EXPECT_EQ(p.in_loop, 0) << "heap allocations in " << r.cycles << " cycles of the real-time deploy loop";
  EXPECT_EQ(r.log_dropped, 0);
  EXPECT_EQ(Lines(p.csv), 1 + 151 + 1);
  std::printf("[ figures  ] real time at 0.25x: %ld cycles, %ld allocations in the loop; period p50 %.1f ms, p99 %.1f "
              "ms, max %.1f ms, %ld overruns\n",
              r.cycles, p.in_loop, r.timing.p50 * 1e3, r.timing.p99 * 1e3, r.timing.max * 1e3, r.timing.overruns);
  std::filesystem::remove_all(p.dir);
}

// A disk that does not keep up, made deterministic: rings of 64 records whose writers take nothing until
// the run ends. Every record past the 64th is dropped, the logs say so in a marker line where the
// records are missing, and the run's exit code is 1 though it completed without a fault.
TEST(DeployLoop, DroppedLogRecordsAreMarkedAndMakeTheExitCodeOne) {
  constexpr size_t kRing = 64;
  const Pair p = RunPair(true, 1.0, 1.0, {}, [](DeployOptions& d) {
    d.test_log_ring = kRing;
    d.test_hold_log_writers = true;
  });
  const DeployResult& r = p.deploy;
  EXPECT_EQ(r.fault, "");
  EXPECT_EQ(r.cycles, 101);
  EXPECT_EQ(ExitCode(r), 1) << r.log_dropped << " records dropped";
  // The CSV: its header (written before the ring), 64 rows, then the marker for the rest of the 102 rows.
  std::ifstream csv(p.csv);
  std::string line, marker;
  long rows = 0;
  for (std::getline(csv, line); std::getline(csv, line);) {
    if (line.rfind("# ", 0) == 0) marker = line; else ++rows;
  }
  EXPECT_EQ(rows, static_cast<long>(kRing));
  EXPECT_EQ(marker,
            fmt::format("# {} records dropped here: the log's ring was full (the disk did not keep up)", 102 - kRing));
  // The candump log: the same marker, then the end line (written by the program, not through the ring).
  std::ifstream can(p.candump);
  long frames = 0, dropped = 0;
  std::string last;
  while (std::getline(can, line)) {
    long n = 0;
    if (std::sscanf(line.c_str(), "# %ld records dropped here", &n) == 1) dropped += n;
    else if (line[0] != '#') ++frames;
    last = line;
  }
  EXPECT_GT(dropped, 0);
  EXPECT_EQ(r.log_dropped, dropped + static_cast<long>(102 - kRing));
  EXPECT_EQ(last.rfind("# crane deploy end: completed; 101 cycles", 0), 0u) << last;
  std::printf("[ figures  ] rings of %zu: %ld records dropped (%ld CSV rows, %ld frame lines kept), exit code %d\n",
              kRing, r.log_dropped, rows, frames, ExitCode(r));
  std::filesystem::remove_all(p.dir);
}

// Where the loop's thread sleeps in a signal handler: a stall of the loop alone (the ECU thread runs on).
void Stall(int) {
  const timespec half{0, 500000000};
  nanosleep(&half, nullptr);
}

// A stall of the loop (here its thread held 500 ms, 12.5 cycles at 0.25x, 1 s into the run) is a fault
// said as a stall in the cycle after it, not "no sensor frame" in the cycles after that.
TEST(DeployLoop, AStallOfTheLoopIsAStallNotASensorTimeout) {
  struct sigaction sa {};
  sa.sa_handler = Stall;
  ASSERT_EQ(sigaction(SIGUSR1, &sa, nullptr), 0);
  const pthread_t loop = pthread_self();
  std::thread staller;
  const Pair p = RunPair(false, 0.25, 3.0, [&](bool entering) {
    if (entering) staller = std::thread([loop] {
      std::this_thread::sleep_for(std::chrono::seconds(1));
      pthread_kill(loop, SIGUSR1);
    });
  });
  staller.join();
  signal(SIGUSR1, SIG_DFL);
  const std::string& f = p.deploy.fault;
  EXPECT_NE(f.find("the control loop stalled: cycle "), std::string::npos) << f;
  EXPECT_NE(f.find("(more than 3 cycles of 40 ms;"), std::string::npos) << f;
  EXPECT_EQ(f.find("sensor"), std::string::npos) << f;
  EXPECT_GT(p.deploy.cycles, 10) << "the stall came 1 s (25 cycles) into the run: " << f;
  // Its log replays to the same fault, in the same cycle, found by the replay in the log's stamps.
  const ReplayResult replay = Replay(p.candump, p.scenario, p.estimator, (p.dir / "replay.csv").string());
  EXPECT_EQ(replay.fault, f);
  EXPECT_FALSE(replay.fault_from_log) << "taken from the end line, not found";
  EXPECT_TRUE(replay.same_end) << replay.logged_end;
  EXPECT_EQ(replay.cycles, p.deploy.cycles);
  std::printf("[ figures  ] deploy: %s\n[ figures  ] replay: %s\n", f.c_str(), replay.fault.c_str());
  std::filesystem::remove_all(p.dir);
}

// The bound itself, on given values: more than max_cycles periods of wall time late.
TEST(Pacer, StallBound) {
  const core::Pacer p(0.01, 0.5, 10);  // 20 ms of wall time a cycle
  EXPECT_EQ(p.Stall(5, 0.060, 3), "");
  EXPECT_EQ(p.Stall(5, 0.059, 3), "");
  EXPECT_EQ(p.Stall(5, 0.0601, 3),
            "the control loop stalled: cycle 5 began 60 ms late (more than 3 cycles of 20 ms; 0 overruns so far)");
}

}  // namespace
}  // namespace crane::runtime
