// The cylinder loops on a reference slower than any valve past eq. 66's transition moves its
// cylinder (docs/controller.md, "During the motion"): the knuckle retracting at 0.2 mm/s on
// average (0.375 mm/s at the peak of the minimum-jerk path; the feedforward's 0.0055 is inside
// the transition 0.01), on the simulated crane, ideal sensors, no compensators.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "sim/model.h"
#include "studies/lockstep.h"

namespace crane::studies {
namespace {

// Largest |x_knuckle - ref_knuckle| [mm] over [from, to] s of a run's CSV.
double KnuckleLagMm(const std::string& csv, double from, double to) {
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  for (std::stringstream h(line); std::getline(h, line, ',');) names.push_back(line);
  int t = -1, x = -1, r = -1;
  for (int i = 0; i < static_cast<int>(names.size()); ++i) {
    if (names[i] == "time_s") t = i;
    if (names[i] == "x_knuckle_m") x = i;
    if (names[i] == "ref_knuckle_m") r = i;
  }
  EXPECT_TRUE(t >= 0 && x >= 0 && r >= 0) << csv;
  double worst = 0.0;
  int rows = 0;
  while (std::getline(in, line)) {
    std::vector<double> v;
    for (std::stringstream s(line); std::getline(s, line, ',');) v.push_back(std::stod(line));
    if (v[t] < from || v[t] > to) continue;
    worst = std::max(worst, std::abs(v[x] - v[r]) * 1e3);
    ++rows;
  }
  EXPECT_GT(rows, 100) << csv;
  return worst;
}

TEST(SlowMotion, IntegralHoldsTheValveAtItsEdgeInsteadOfStickAndSlip) {
  const auto model = sim::LoadModel(sim::DefaultModelPath(), {});
  const auto dir = std::filesystem::temp_directory_path() / ("crane-slow-motion-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  auto lag = [&](bool slow) {
    RunSpec s;
    s.name = slow ? "slow" : "rest-only";
    s.payload_kg = 581.0;
    s.from = {0.45, 0.626, 3.0};
    s.to = {0.45, 0.622, 3.0};
    s.path_start = 0.5;
    s.path_duration = 20.0;
    s.duration = 22.0;
    s.controller.static_compensation = s.controller.dynamic_compensation = false;
    s.controller.integral_in_slow_motion = slow;
    const std::string csv = (dir / (s.name + ".csv")).string();
    const auto r = RunLockstep(model.get(), s, nullptr, csv);
    EXPECT_TRUE(r.completed) << r.failure;
    // From 8 s: the integral has found the valve's edge once (the first 0.2 mm are the same).
    return KnuckleLagMm(csv, 8.0, 14.0);
  };
  const double before = lag(false), after = lag(true);
  std::printf("[ figures  ] knuckle at 0.2 mm/s, 8-14 s: lag up to %.3f mm reset at every crossing, %.3f mm with "
              "the integral in slow motion\n", before, after);
  EXPECT_GT(before, 0.15) << "stick and slip: the integral thrown away at every crossing";
  EXPECT_LT(after, 0.06);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace crane::studies
