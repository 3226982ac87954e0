// The damping fit's cost on a batch case's signal: 25 s at 100 Hz (2500 samples) after the
// impulse, one mode or two (the dominant decay plus a light ringing), and with max_modes = 1.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "metrics/damping.h"

namespace {

struct Signal {
  std::vector<double> t, y;
};

// 2.5 m offset, 10 mm at 3 rad/s zeta 0.55, plus `ringing` m at 7 rad/s zeta 0.03; 20 um noise, 1 um steps.
Signal Response(double ringing) {
  Signal s;
  std::mt19937 rng(1);
  std::normal_distribution<double> n(0.0, 2e-5);
  for (int k = 0; k < 2500; ++k) {
    const double t = k * 0.01;
    double y = 2.5 + 0.01 * std::exp(-1.65 * t) * std::sin(3.0 * std::sqrt(1 - 0.55 * 0.55) * t);
    y += ringing * std::exp(-0.21 * t) * std::sin(7.0 * std::sqrt(1 - 0.03 * 0.03) * t) + n(rng);
    s.t.push_back(t);
    s.y.push_back(1e-6 * std::round(y / 1e-6));
  }
  return s;
}

void BM_FitDampedMode(benchmark::State& state) {
  const Signal s = Response(state.range(0) ? 1e-3 : 0.0);
  crane::metrics::DampingFitOptions o;
  o.max_modes = static_cast<int>(state.range(1));
  for (auto _ : state) benchmark::DoNotOptimize(crane::metrics::FitDampedMode(s.t, s.y, 0.0, o));
}
// (second mode present, max_modes)
BENCHMARK(BM_FitDampedMode)->Args({0, 1})->Args({0, 2})->Args({1, 1})->Args({1, 2})->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
