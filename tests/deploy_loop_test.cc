// The deployment loop in one process: crane deploy's RunDeploy and the
// virtual ECU's RunEcuSim on two threads over UDP on loopback, in the
// synchronous mode (deterministic). Checks that the cyclic loop allocates
// nothing on its thread (its logs go through preallocated rings to writer
// threads), and that its logs are complete.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <new>
#include <random>
#include <thread>

#include "backends/deploy/deploy.h"
#include "ecu/ecu_sim.h"
#include "controller/estimator/estimator.h"
#include "studies/paper_experiments.h"

#include "tests/alloc_counter.h"

namespace crane::deploy {
namespace {

long Lines(const std::string& path) {
  std::ifstream in(path);
  long n = 0;
  std::string line;
  while (std::getline(in, line)) ++n;
  return n;
}

TEST(DeployLoop, SyncModeAllocatesNothingInTheCycleAndLogsEveryCycle) {
  const auto dir = std::filesystem::temp_directory_path() / fmt::format("crane-loop-{}", getpid());
  std::filesystem::create_directories(dir);
  std::mt19937 rng(static_cast<unsigned>(getpid()));
  const int port = 40000 + 2 * static_cast<int>(rng() % 10000);

  scenario::Scenario sc = scenario::LoadScenario(scenario::ScenarioDir() + "/lab-path/compensated.yaml");
  sc.run.duration = 6.0;  // the path's first seconds: every block of the controller at work
  const auto estimator = controller::DeflectionEstimator::Load(scenario::DefaultWeightsPath());

  ecu::EcuSimOptions e;
  e.can = fmt::format("udp:{}:{}", port + 1, port);
  e.scenario = sc;
  e.sync = true;
  e.wait_s = 30.0;
  ecu::EcuSimResult ecu;
  std::thread ecu_thread([&] { ecu = ecu::RunEcuSim(e); });

  DeployOptions d;
  d.can = fmt::format("udp:{}:{}", port, port + 1);
  d.scenario = sc;
  d.estimator = &estimator;
  d.sync = true;
  d.connect_timeout_s = 30.0;  // the ECU thread compiles its model first
  d.csv = (dir / "deploy.csv").string();
  d.candump = (dir / "deploy.log").string();
  long in_loop = -1;
  g_count_all_threads = false;  // only the loop's thread
  d.loop_hook = [&](bool entering) {
    if (entering) {
      g_allocations = 0;
      t_count_allocations = true;
    } else {
      t_count_allocations = false;
      in_loop = g_allocations.load();
    }
  };
  const DeployResult r = RunDeploy(d);
  ecu_thread.join();

  EXPECT_EQ(r.fault, "");
  EXPECT_EQ(r.cycles, 601);
  EXPECT_EQ(in_loop, 0) << "heap allocations in " << r.cycles << " cycles of the deploy loop";
  EXPECT_EQ(r.log_dropped, 0);
  EXPECT_EQ(Lines(d.csv), 1 + 601 + 1);  // header, every cycle, the final neutral row
  // Per cycle 4 frames in and 4 out, plus the handshake's and the end's.
  EXPECT_GE(Lines(d.candump), 8 * 601);
  EXPECT_EQ(ecu.cycles, 601) << ecu.ended;
  std::printf("[ figures  ] %ld cycles, %ld allocations in the loop, %ld log lines\n", r.cycles, in_loop,
              Lines(d.candump));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace crane::deploy
